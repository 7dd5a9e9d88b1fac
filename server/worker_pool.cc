#include "worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include <grpcpp/support/status.h>

#include <csignal>

#include "framing.h"
#include "request_log.h"
#include "status_mapping.h"

extern char** environ;

namespace aquavis::service {
namespace {

double Since(Job::Clock::time_point t) {
  return std::chrono::duration<double>(Job::Clock::now() - t).count();
}

worker::WorkerReply Error(std::uint64_t id, grpc::StatusCode code, const std::string& message) {
  worker::WorkerReply r;
  r.set_id(id);
  r.set_code(static_cast<int>(code));
  r.set_message(message);
  return r;
}

}  // namespace

WorkerPool::WorkerPool(PoolOptions options, Metrics* metrics)
    : options_(std::move(options)), metrics_(metrics) {}

WorkerPool::~WorkerPool() { Stop(); }

// PR_SET_PDEATHSIG (worker.cc) fires when the spawning *thread* ends, so workers are launched by
// threads that live as long as their workers: the one calling Start(), or the slot's own thread.
bool WorkerPool::Launch(Slot* slot, std::string* error) {
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0) {
    *error = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  if (::pipe2(out, O_CLOEXEC) != 0) {
    *error = std::string("pipe: ") + std::strerror(errno);
    ::close(in[0]);
    ::close(in[1]);
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);  // the front end ignores it; a worker may die of it
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  // argv[0] names the worker and its slot ("aquavis-server: worker 0"), what ps shows once the
  // worker has blanked its other arguments (main.cc).
  std::vector<std::string> args = options_.args;
  if (!args.empty()) args[0] += ": worker " + std::to_string(slot->index);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, options_.executable.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(in[0]);
  ::close(out[1]);
  if (rc != 0) {
    *error = "cannot start worker '" + options_.executable + "': " + std::strerror(rc);
    ::close(in[1]);
    ::close(out[0]);
    return false;
  }
  // The front end's ends only (the worker's are other open files): reads and writes wait with
  // a deadline (framing.h), so a stopped worker cannot block a slot forever.
  ::fcntl(in[1], F_SETFL, ::fcntl(in[1], F_GETFL) | O_NONBLOCK);
  ::fcntl(out[0], F_SETFL, ::fcntl(out[0], F_GETFL) | O_NONBLOCK);
  slot->pid = pid;
  slot->to_worker = in[1];
  slot->from_worker = out[0];
  return true;
}

bool WorkerPool::Handshake(Slot* slot, std::string* error) {
  const pid_t pid = slot->pid;
  // The worker says ready after its warm-up plan.
  const auto deadline =
      Job::Clock::now() + std::chrono::duration_cast<Job::Clock::duration>(
                              std::chrono::duration<double>(options_.ready_timeout));
  worker::WorkerReply hello;
  bool timed_out = false;
  if (!ReadFrame(slot->from_worker, &hello, deadline, &timed_out) || !hello.ready()) {
    std::string how;
    if (timed_out) ::kill(pid, SIGKILL);
    Reap(slot, &how);
    *error = "worker " + std::to_string(pid) + " did not become ready (" +
             (timed_out ? "timed out" : how) + ")";
    return false;
  }
  Log(LogLevel::kInfo,
      "worker " + std::to_string(slot->index) + " ready, pid " + std::to_string(pid));
  return true;
}

void WorkerPool::Reap(Slot* slot, std::string* how) {
  {
    std::lock_guard<std::mutex> lock(slot->write_mu);
    if (slot->to_worker >= 0) ::close(slot->to_worker);
    slot->to_worker = -1;
  }
  if (slot->from_worker >= 0) ::close(slot->from_worker);
  slot->from_worker = -1;
  const pid_t pid = slot->pid;
  if (pid <= 0) return;
  int st = 0;
  pid_t r = ::waitpid(pid, &st, WNOHANG);
  if (r == 0) {
    // Alive but unusable (a protocol error): stop it. A worker exits on EOF within a solve.
    for (int i = 0; i < 50 && r == 0; ++i) {
      ::usleep(10000);
      r = ::waitpid(pid, &st, WNOHANG);
    }
    if (r == 0) {
      ::kill(pid, SIGKILL);
      r = ::waitpid(pid, &st, 0);
    }
  }
  if (r == pid && WIFSIGNALED(st)) {
    *how = "was killed by signal " + std::to_string(WTERMSIG(st)) + " (" +
           ::strsignal(WTERMSIG(st)) + ")";
  } else if (r == pid && WIFEXITED(st)) {
    *how = "exited with status " + std::to_string(WEXITSTATUS(st));
  } else {
    *how = "stopped answering";
  }
  slot->pid = -1;
}

Status WorkerPool::Start() {
  std::signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe gives EPIPE, not a signal
  for (int i = 0; i < options_.workers; ++i) {
    auto slot = std::make_unique<Slot>();
    slot->index = i;
    slots_.push_back(std::move(slot));
  }
  // Launched from this thread, warm-ups waited for in parallel.
  std::vector<std::string> errors(slots_.size());
  std::vector<std::thread> starters;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (Launch(slots_[i].get(), &errors[i])) {
      starters.emplace_back([&, i] { Handshake(slots_[i].get(), &errors[i]); });
    }
  }
  for (std::thread& t : starters) t.join();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i]->pid <= 0) {
      for (auto& s : slots_) {
        std::string how;
        if (s->pid > 0) Reap(s.get(), &how);
      }
      return Status::Internal(errors[i]);
    }
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    started_ = true;
  }
  if (metrics_) metrics_->SetWorkers(options_.workers);
  for (auto& s : slots_) {
    Slot* slot = s.get();
    slot->thread = std::thread([this, slot] { Run(slot); });
  }
  return Status::Ok();
}

void WorkerPool::UpdateGauges() {
  if (metrics_ == nullptr) return;
  metrics_->SetInFlight(running_);
  metrics_->SetQueued(static_cast<int>(queue_.size()));
}

bool WorkerPool::Holds(const Slot& slot, const Job& job) const {
  for (const auto& [field, digest] : job.needs) {
    if (slot.held.count(digest) == 0) return false;
  }
  return true;
}

std::vector<std::string> WorkerPool::MissingFor(const Job& job) const {
  if (job.needs.empty()) return {};
  const Slot* best = nullptr;
  std::size_t best_count = 0;
  for (const auto& s : slots_) {
    std::size_t count = 0;
    for (const auto& need : job.needs) count += s->held.count(need.second);
    if (count == job.needs.size()) return {};
    if (best == nullptr || count > best_count) {
      best = s.get();
      best_count = count;
    }
  }
  std::vector<std::string> fields;
  for (const auto& [field, digest] : job.needs) {
    if (best == nullptr || best->held.count(digest) == 0) fields.push_back(field);
  }
  return fields;
}

std::vector<std::unique_ptr<Job>> WorkerPool::TakeOrphans() {
  std::vector<std::unique_ptr<Job>> out;
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (!MissingFor(**it).empty()) {
      out.push_back(std::move(*it));
      it = queue_.erase(it);
    } else {
      ++it;
    }
  }
  if (!out.empty()) UpdateGauges();
  return out;
}

void WorkerPool::AnswerOrphans(std::vector<std::unique_ptr<Job>> orphans) {
  for (auto& job : orphans) {
    worker::WorkerReply r;
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (const std::string& f : MissingFor(*job)) r.add_missing(f);
    }
    if (r.missing_size() == 0) r.add_missing(job->needs.front().first);
    r.set_id(job->id);
    const grpc::Status st =
        CloudsNotHeld({r.missing().begin(), r.missing().end()}, job->delta,
                      "the solver worker that held this cloud dropped it while the call waited");
    r.set_code(static_cast<int>(st.error_code()));
    r.set_message(st.error_message());
    r.set_map_misses(r.missing_size());
    job->done(r, Since(job->enqueued));
  }
}

void WorkerPool::Record(Slot* slot, const worker::WorkerReply& reply) {
  for (const std::string& d : reply.cached()) slot->held.insert(d);
  for (const std::string& d : reply.evicted()) slot->held.erase(d);
  if (metrics_) metrics_->SetCacheBytes(slot->index, static_cast<double>(reply.cache_bytes()));
}

WorkerPool::Admit WorkerPool::Submit(std::unique_ptr<Job> job, std::vector<std::string>* missing) {
  std::lock_guard<std::mutex> lock(mu_);
  if (stopping_ || !started_) return Admit::kStopped;
  if (running_ + static_cast<int>(queue_.size()) >= capacity()) return Admit::kFull;
  if (std::vector<std::string> fields = MissingFor(*job); !fields.empty()) {
    if (missing != nullptr) *missing = std::move(fields);
    return Admit::kMissing;
  }
  job->enqueued = Job::Clock::now();
  queue_.push_back(std::move(job));
  UpdateGauges();
  cv_.notify_one();
  return Admit::kAccepted;
}

void WorkerPool::Cancel(std::uint64_t id) {
  std::unique_ptr<Job> removed;
  Slot* target = nullptr;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if ((*it)->id == id) {
        removed = std::move(*it);
        queue_.erase(it);
        UpdateGauges();
        break;
      }
    }
    if (!removed) {
      for (auto& s : slots_) {
        if (s->current == id) target = s.get();
      }
    }
  }
  if (removed) {
    removed->done(Error(id, grpc::StatusCode::CANCELLED, "cancelled while waiting for a worker"),
                  Since(removed->enqueued));
  } else if (target != nullptr) {
    worker::WorkerRequest cancel;
    cancel.set_id(id);
    cancel.set_cancel(true);
    std::lock_guard<std::mutex> lock(target->write_mu);
    // A stopped worker must not block the canceller: the hang check deals with it.
    if (target->to_worker >= 0) {
      WriteFrame(target->to_worker, cancel, Job::Clock::now() + std::chrono::seconds(1));
    }
  }
}

void WorkerPool::Replace(Slot* slot, const char* reason, std::string* how) {
  const pid_t pid = slot->pid;
  Reap(slot, how);
  std::vector<std::unique_ptr<Job>> orphans;
  {
    std::lock_guard<std::mutex> lock(mu_);
    slot->held.clear();  // the new worker's cache starts empty
    orphans = TakeOrphans();
  }
  if (metrics_) metrics_->SetCacheBytes(slot->index, 0);
  AnswerOrphans(std::move(orphans));
  Log(LogLevel::kWarn, "worker " + std::to_string(slot->index) + " (pid " + std::to_string(pid) +
                           ") " + *how + "; restarting it");
  if (metrics_) metrics_->WorkerRestarted(reason);
  std::string error;
  if (!Launch(slot, &error) || !Handshake(slot, &error)) {
    Log(LogLevel::kError, "worker restart failed: " + error);
  }
}

bool WorkerPool::IdleWorkerAlive(const Slot& slot) const {
  if (slot.pid <= 0 || slot.from_worker < 0) return false;
  // An idle worker writes nothing: anything readable is its end of file (or garbage).
  pollfd p{slot.from_worker, POLLIN, 0};
  return ::poll(&p, 1, 0) == 0;
}

std::unique_ptr<Job> WorkerPool::NextJob(Slot* slot) {
  std::unique_lock<std::mutex> lock(mu_);
  // The first queued job this worker can take: one naming no cloud, or clouds it holds.
  const auto eligible = [&] {
    return std::find_if(queue_.begin(), queue_.end(),
                        [&](const std::unique_ptr<Job>& j) { return Holds(*slot, *j); });
  };
  while (!stopping_ && eligible() == queue_.end()) {
    if (cv_.wait_for(lock, kIdleCheckInterval,
                     [&] { return stopping_ || eligible() != queue_.end(); })) {
      break;
    }
    if (slot->pid > 0 && !IdleWorkerAlive(*slot)) {
      lock.unlock();  // the warm-up of the replacement takes a while; other slots go on
      std::string how;
      Replace(slot, "died_idle", &how);
      lock.lock();
    }
  }
  const auto it = eligible();
  if (stopping_ || it == queue_.end()) return nullptr;  // stopping
  std::unique_ptr<Job> job = std::move(*it);
  queue_.erase(it);
  slot->current = job->id;
  ++running_;
  UpdateGauges();
  return job;
}

WorkerPool::Exchange WorkerPool::Send(Slot* slot, const worker::WorkerRequest& req,
                                      Job::Clock::time_point hang_at, worker::WorkerReply* reply) {
  bool timed_out = false;
  {
    std::lock_guard<std::mutex> lock(slot->write_mu);
    if (!WriteFrame(slot->to_worker, req, hang_at, &timed_out)) {
      return timed_out ? Exchange::kHung : Exchange::kNotStarted;
    }
  }
  bool accepted = false;
  while (true) {
    worker::WorkerReply msg;
    if (!ReadFrame(slot->from_worker, &msg, hang_at, &timed_out)) {
      if (timed_out) return Exchange::kHung;
      return accepted ? Exchange::kDiedRunning : Exchange::kNotStarted;
    }
    if (msg.id() != req.id()) return Exchange::kDiedRunning;  // a protocol error: unusable
    if (!msg.accepted()) {
      *reply = std::move(msg);
      return Exchange::kAnswered;
    }
    accepted = true;
  }
}

worker::WorkerReply WorkerPool::Dispatch(Slot* slot, Job* job) {
  if (*job->cancelled) {
    return Error(job->id, grpc::StatusCode::CANCELLED, "cancelled before a worker took it");
  }
  if (job->stop_at && Job::Clock::now() >= *job->stop_at) {
    return Error(job->id, grpc::StatusCode::DEADLINE_EXCEEDED,
                 "the call's deadline passed while it waited for a worker");
  }
  std::string how;
  if (slot->pid > 0 && !IdleWorkerAlive(*slot)) Replace(slot, "died_idle", &how);
  worker::WorkerRequest req;
  req.set_id(job->id);
  req.set_method(job->method);
  req.set_request(std::move(job->request));
  req.set_time_budget(job->time_budget);
  req.set_max_points(options_.max_points);
  req.set_max_voxels(options_.max_voxels);
  if (job->stop_at) req.set_stop_at_ns(job->stop_at->time_since_epoch().count());
  const double budget = job->time_budget > 0 ? job->time_budget : options_.unbudgeted_limit;
  for (int attempt = 0;; ++attempt) {
    if (slot->pid <= 0) {
      return Error(job->id, grpc::StatusCode::UNAVAILABLE, "no solver worker could be started");
    }
    const auto margin = std::chrono::duration_cast<Job::Clock::duration>(
        std::chrono::duration<double>(options_.hang_margin));
    Job::Clock::time_point hang_at =
        Job::Clock::now() +
        std::chrono::duration_cast<Job::Clock::duration>(std::chrono::duration<double>(budget)) +
        margin;
    if (job->stop_at) hang_at = std::min(hang_at, *job->stop_at + margin);
    worker::WorkerReply reply;
    const pid_t pid = slot->pid;
    const Exchange e = Send(slot, req, hang_at, &reply);
    if (e == Exchange::kAnswered) return reply;
    const std::string worker = "the solver worker (pid " + std::to_string(pid) + ") ";
    if (e == Exchange::kHung) {
      ::kill(pid, SIGKILL);
      Replace(slot, "hung", &how);
      return Error(job->id, grpc::StatusCode::INTERNAL,
                   worker + "did not answer within its budget plus the hang margin; it was " +
                       "killed and replaced");
    }
    Replace(slot, e == Exchange::kNotStarted ? "died_idle" : "died_running", &how);
    const bool retry = e == Exchange::kNotStarted && attempt == 0 && !*job->cancelled &&
                       !(job->stop_at && Job::Clock::now() >= *job->stop_at);
    if (retry) {
      Log(LogLevel::kWarn, "request " + std::to_string(job->id) + ": its worker " + how +
                               " before starting it; retrying once on the replacement");
      if (metrics_) metrics_->WorkerRetry();
      continue;
    }
    return Error(job->id, grpc::StatusCode::INTERNAL,
                 worker + how +
                     (e == Exchange::kNotStarted ? " before starting this request, twice"
                                                 : " while handling this request") +
                     "; it has been restarted");
  }
}

void WorkerPool::Run(Slot* slot) {
  while (std::unique_ptr<Job> job = NextJob(slot)) {
    const double queued_s = Since(job->enqueued);
    const worker::WorkerReply reply = Dispatch(slot, job.get());
    std::vector<std::unique_ptr<Job>> orphans;
    {
      std::lock_guard<std::mutex> lock(mu_);
      slot->current = 0;
      --running_;
      Record(slot, reply);
      orphans = TakeOrphans();
      UpdateGauges();
      cv_.notify_all();  // a job waiting for a cloud this worker now holds
    }
    job->done(reply, queued_s);
    AnswerOrphans(std::move(orphans));
  }
}

void WorkerPool::Stop() {
  std::deque<std::unique_ptr<Job>> drained;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return;
    stopping_ = true;
    drained.swap(queue_);
    UpdateGauges();
    cv_.notify_all();
  }
  for (auto& job : drained) {
    job->done(Error(job->id, grpc::StatusCode::UNAVAILABLE, "the server is shutting down"),
              Since(job->enqueued));
  }
  for (auto& s : slots_) {
    if (s->thread.joinable()) s->thread.join();
  }
  // Close every worker's stdin first, so that they all exit together, then reap them.
  for (auto& s : slots_) {
    std::lock_guard<std::mutex> lock(s->write_mu);
    if (s->to_worker >= 0) ::close(s->to_worker);
    s->to_worker = -1;
  }
  for (auto& s : slots_) {
    std::string how;
    if (s->pid > 0) Reap(s.get(), &how);
  }
}

int WorkerPool::running() const {
  std::lock_guard<std::mutex> lock(mu_);
  return running_;
}

bool WorkerPool::Full() const {
  std::lock_guard<std::mutex> lock(mu_);
  return running_ + static_cast<int>(queue_.size()) >= capacity();
}

int WorkerPool::admitted() const {
  std::lock_guard<std::mutex> lock(mu_);
  return running_ + static_cast<int>(queue_.size());
}

int WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(queue_.size());
}

std::vector<pid_t> WorkerPool::worker_pids() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<pid_t> out;
  for (const auto& s : slots_) out.push_back(s->pid);
  return out;
}

}  // namespace aquavis::service

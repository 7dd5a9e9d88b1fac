// The front end's pool of solver worker processes (worker.h), one solve at a time each, so that
// the service scales with cores although Ipopt/MUMPS cannot run two solves in one process.
//
// Admission control: at most `workers` jobs run and `queue` wait; Submit() refuses the next one
// at once (kFull) instead of letting it wait. A job is answered exactly once through its `done`
// callback: with the worker's reply, or with CANCELLED (cancelled while queued), UNAVAILABLE
// (pool stopping) or INTERNAL (its worker died or hung; the worker is replaced, the pool goes on).
//
// Worker faults:
//  - an idle worker is checked every kIdleCheckInterval (its stdout closes when it dies) and, when
//    it is gone, replaced before a job reaches it;
//  - a job whose worker dies before accepting it (the worker acknowledges every job it reads,
//    worker.proto) never started: it is retried once on the replacement;
//  - a worker that neither answers nor dies (stopped, deadlocked, or in a step that ignores the
//    stop condition) is killed once its job has run its budget (the time budget, or
//    PoolOptions::unbudgeted_limit for methods without one; the call's deadline when earlier)
//    plus PoolOptions::hang_margin, and the job is answered INTERNAL.
//
// Maps by digest (map_cache.h): each worker keeps the clouds it was sent with their digests and
// says in every reply what it gained and dropped; the pool keeps that directory. A job that names
// clouds by digest (Job::needs) goes only to a worker holding all of them, waiting for it when
// it is busy; one that no worker can serve is refused at once (kMissing), and a queued one whose
// holder dropped the cloud or died is answered NOT_FOUND, so that the client sends the cloud.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "aquavis/convert/convert.h"
#include "metrics.h"
#include "worker.pb.h"

namespace aquavis::service {

struct PoolOptions {
  int workers = 1;         ///< >= 1
  int queue = 2;           ///< >= 0
  std::string executable;  ///< the worker binary (this server's own, via /proc/self/exe)
  /// argv of a worker, argv[0] included (suffixed ": worker N", N the worker's slot from 0)
  std::vector<std::string> args;
  double ready_timeout = 120.0;  ///< seconds a new worker gets for its warm-up
  /// Seconds a job may run past its budget (or deadline) before its worker is deemed hung and
  /// killed, > 0. Covers the steps that do not poll the stop condition and the reply's transfer.
  double hang_margin = 10.0;
  /// Seconds of budget for jobs that carry none (ExtractObjectives, EvaluateTrajectory), > 0.
  double unbudgeted_limit = convert::kDefaultMaxBudget;
  /// --max-points, sent with each job for a delta's result (0: no limit).
  std::size_t max_points = 0;
  /// --max-voxels, sent with each job for clouds resolved by digest or delta (0: no limit).
  std::size_t max_voxels = 0;
};

/// How often an idle worker is checked for life.
constexpr std::chrono::milliseconds kIdleCheckInterval{100};

struct Job {
  using Clock = std::chrono::steady_clock;
  std::uint64_t id = 0;
  worker::WorkerRequest::Method method = worker::WorkerRequest::PLAN;
  std::string request;  ///< serialized aquavis.v1 request
  double time_budget = 0;
  std::optional<Clock::time_point> stop_at;  ///< the call's deadline minus the margin
  Clock::time_point enqueued = Clock::now();
  /// Set when the call is cancelled (possibly before Submit): checked when a worker picks it up.
  std::shared_ptr<std::atomic<bool>> cancelled = std::make_shared<std::atomic<bool>>(false);
  /// Clouds the job names by digest without their bytes: (the field, e.g. "obstacle_cloud", and
  /// its 32-byte digest). Only a worker holding every one of them takes the job.
  std::vector<std::pair<std::string, std::string>> needs;
  bool delta = false;  ///< the obstacle cloud is named as a delta of its base (for messages)
  /// Called exactly once, from a pool thread, with the reply and the seconds spent queued.
  std::function<void(const worker::WorkerReply& reply, double queued_s)> done;
};

class WorkerPool {
 public:
  enum class Admit { kAccepted, kFull, kStopped, kMissing };

  WorkerPool(PoolOptions options, Metrics* metrics);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Spawns every worker and waits for their ready handshakes. kInternal with the first worker's
  /// failure (none left running) otherwise.
  Status Start();
  /// kMissing: the job names clouds no worker holds; `missing` (when given) gets their fields.
  Admit Submit(std::unique_ptr<Job> job, std::vector<std::string>* missing = nullptr);
  /// The call behind job `id` is gone: a queued job is answered CANCELLED now, a running one
  /// gets a cancel message (its solve stops within one Ipopt iteration). Unknown ids: no-op.
  void Cancel(std::uint64_t id);
  /// Refuses new jobs, answers queued ones UNAVAILABLE, lets running ones finish, then closes
  /// the workers and reaps them.
  void Stop();

  int running() const;
  int queued() const;
  /// running() + queued(), read together: the calls the pool holds now.
  int admitted() const;
  /// Every worker busy and the queue full now: a Submit would answer kFull. (A hint for shedding
  /// load before the request is parsed; Submit stays the decision.)
  bool Full() const;
  int capacity() const { return options_.workers + options_.queue; }
  int workers() const { return options_.workers; }
  std::vector<pid_t> worker_pids() const;

 private:
  struct Slot {
    int index = 0;
    std::atomic<pid_t> pid{-1};
    int to_worker = -1;
    int from_worker = -1;
    std::mutex write_mu;         // cancel messages come from other threads
    std::uint64_t current = 0;   // running job id, 0 when idle (guarded by the pool's mu_)
    std::set<std::string> held;  // digests its worker's map cache holds (guarded by mu_)
    std::thread thread;
  };
  /// What became of one job sent to a worker.
  enum class Exchange { kAnswered, kNotStarted, kDiedRunning, kHung };

  bool Launch(Slot* slot, std::string* error);     // posix_spawn
  bool Handshake(Slot* slot, std::string* error);  // wait for the ready message
  void Reap(Slot* slot, std::string* how);
  /// Reaps the slot's worker and starts another; `how` says what became of the old one.
  void Replace(Slot* slot, const char* reason, std::string* how);
  /// True when the slot's idle worker is still there (nothing on its stdout, no hang-up).
  bool IdleWorkerAlive(const Slot& slot) const;
  std::unique_ptr<Job> NextJob(Slot* slot);  // nullptr: stopping
  /// With mu_ held: the fields of `job`'s needs that no single worker holds together with the
  /// rest (empty: some worker can take it).
  std::vector<std::string> MissingFor(const Job& job) const;
  bool Holds(const Slot& slot, const Job& job) const;  // with mu_ held
  /// With mu_ held: queued jobs no worker can take any more (their clouds were dropped).
  std::vector<std::unique_ptr<Job>> TakeOrphans();
  /// Answers orphans NOT_FOUND (without mu_).
  void AnswerOrphans(std::vector<std::unique_ptr<Job>> orphans);
  /// The slot's directory entry from its worker's reply.
  void Record(Slot* slot, const worker::WorkerReply& reply);
  Exchange Send(Slot* slot, const worker::WorkerRequest& req, Job::Clock::time_point hang_at,
                worker::WorkerReply* reply);
  worker::WorkerReply Dispatch(Slot* slot, Job* job);
  void Run(Slot* slot);
  void UpdateGauges();  // with mu_ held

  PoolOptions options_;
  Metrics* metrics_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::unique_ptr<Job>> queue_;
  std::vector<std::unique_ptr<Slot>> slots_;
  int running_ = 0;
  bool stopping_ = false;
  bool started_ = false;
};

}  // namespace aquavis::service

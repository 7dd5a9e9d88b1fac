#include "planner_service.h"

#include <grpcpp/support/byte_buffer.h>

#include <chrono>
#include <memory>
#include <optional>

#include "aquavis/program/build_info.h"
#include "aquavis/v1/metadata.h"
#include "aquavis/v1/planner_service.pb.h"
#include "request_log.h"
#include "status_mapping.h"

namespace aquavis::service {

using convert::FromProto;
using convert::Limits;
using convert::RequestPoints;
namespace {

using Clock = std::chrono::steady_clock;

const char* MethodName(worker::WorkerRequest::Method m) {
  switch (m) {
    case worker::WorkerRequest::PLAN:
      return "Plan";
    case worker::WorkerRequest::EXTRACT_OBJECTIVES:
      return "ExtractObjectives";
    case worker::WorkerRequest::EVALUATE_TRAJECTORY:
      return "EvaluateTrajectory";
    default:
      return "Unknown";
  }
}

std::string Flatten(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  std::string out;
  if (!buffer.Dump(&slices).ok()) return out;
  out.reserve(buffer.Length());
  for (const grpc::Slice& s : slices)
    out.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return out;
}

// A reactor per call: forwards cancellation (client cancel, deadline, shutdown) to the pool and
// deletes itself when gRPC is done with the call.
// The flag is shared with the job: a cancel that comes before the job reaches the pool is seen
// when a worker picks it up.
class CallReactor final : public grpc::ServerUnaryReactor {
 public:
  CallReactor(WorkerPool* pool, std::uint64_t id)
      : pool_(pool), id_(id), cancelled_(std::make_shared<std::atomic<bool>>(false)) {}
  const std::shared_ptr<std::atomic<bool>>& cancelled() const { return cancelled_; }
  void OnCancel() override {
    *cancelled_ = true;
    pool_->Cancel(id_);
  }
  void OnDone() override { delete this; }

 private:
  WorkerPool* pool_;
  std::uint64_t id_;
  std::shared_ptr<std::atomic<bool>> cancelled_;
};

// The verified client certificate's identities in the policy's spelling (authz_policy.h).
std::vector<std::string> Identities(const grpc::AuthContext* ctx) {
  std::vector<std::string> out;
  if (ctx == nullptr || !ctx->IsPeerAuthenticated()) return out;
  for (const grpc::string_ref& v : ctx->FindPropertyValues("x509_common_name")) {
    out.push_back("cn:" + std::string(v.data(), v.size()));
  }
  for (const grpc::string_ref& v : ctx->FindPropertyValues("x509_subject_alternative_name")) {
    out.push_back("san:" + std::string(v.data(), v.size()));
  }
  return out;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

// What the front end learns from a request besides its validity.
struct Checked {
  std::size_t points = 0;
  double budget = 0;
  /// Clouds named by digest without their bytes: (field, digest), for the pool's routing.
  std::vector<std::pair<std::string, std::string>> needs;
  bool delta = false;  ///< the obstacle cloud is named as a delta of its base
};

// The clouds a scene names by reference: the worker must hold them (a delta needs its base).
std::vector<std::pair<std::string, std::string>> Needs(const v1::Scene& scene) {
  std::vector<std::pair<std::string, std::string>> out;
  if (scene.has_obstacle_cloud_delta()) {
    out.emplace_back("obstacle_cloud", scene.obstacle_cloud_delta().base_digest());
  } else if (convert::ObstaclesByReference(scene)) {
    out.emplace_back("obstacle_cloud", scene.obstacle_cloud_digest());
  }
  if (convert::FeaturesByReference(scene)) {
    out.emplace_back("feature_cloud", scene.feature_cloud_digest());
  }
  return out;
}

// Translation and validation only: the request is checked here, planned in a worker. A cloud
// named by reference is checked when the worker resolves it (convert.h, ResolvedClouds).
template <typename Proto>
grpc::Status Check(const std::string& bytes, const Limits& limits, Checked* out) {
  Proto msg;
  if (!msg.ParseFromString(bytes)) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "request: the bytes do not parse as " + msg.GetTypeName()};
  }
  out->points = RequestPoints(msg);
  auto call = FromProto(msg, limits);
  if (!call.ok()) return ToGrpc(call.status());
  if constexpr (std::is_same_v<Proto, v1::PlanRequest>) {
    out->budget = call->request().planner.time_budget;
  }
  if constexpr (!std::is_same_v<Proto, v1::ExtractObjectivesRequest>) {
    out->needs = Needs(msg.scene());
    out->delta = msg.scene().has_obstacle_cloud_delta();
  }
  return grpc::Status::OK;
}

std::string JoinFields(const std::vector<std::string>& fields) {
  std::string out;
  for (const std::string& f : fields) out += (out.empty() ? "" : ",") + f;
  return out;
}

}  // namespace

grpc::Status PlannerServiceImpl::AtCapacity() const {
  return {grpc::StatusCode::RESOURCE_EXHAUSTED,
          "the server is at capacity: every solver worker is busy and the queue is full (" +
              std::to_string(pool_->capacity()) + " calls); retry later"};
}

PlannerServiceImpl::PlannerServiceImpl(WorkerPool* pool, Metrics* metrics, Limits limits,
                                       const AuthzPolicy* policy)
    : pool_(pool), metrics_(metrics), limits_(limits), policy_(policy) {}

grpc::ServerUnaryReactor* PlannerServiceImpl::Plan(grpc::CallbackServerContext* context,
                                                   const grpc::ByteBuffer* request,
                                                   grpc::ByteBuffer* response) {
  return Handle(worker::WorkerRequest::PLAN, context, request, response);
}

grpc::ServerUnaryReactor* PlannerServiceImpl::ExtractObjectives(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request,
    grpc::ByteBuffer* response) {
  return Handle(worker::WorkerRequest::EXTRACT_OBJECTIVES, context, request, response);
}

grpc::ServerUnaryReactor* PlannerServiceImpl::EvaluateTrajectory(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request,
    grpc::ByteBuffer* response) {
  return Handle(worker::WorkerRequest::EVALUATE_TRAJECTORY, context, request, response);
}

namespace {

grpc::Status CheckRequest(worker::WorkerRequest::Method method, const std::string& bytes,
                          const Limits& limits, Checked* out) {
  switch (method) {
    case worker::WorkerRequest::PLAN:
      return Check<v1::PlanRequest>(bytes, limits, out);
    case worker::WorkerRequest::EXTRACT_OBJECTIVES:
      return Check<v1::ExtractObjectivesRequest>(bytes, limits, out);
    default:
      return Check<v1::EvaluateTrajectoryRequest>(bytes, limits, out);
  }
}

// When the worker must stop: the call's deadline less the margin, on the steady clock of the
// call's receipt t0; nullopt without a deadline.
std::optional<Clock::time_point> StopAt(const grpc::CallbackServerContext* context,
                                        Clock::time_point t0) {
  const auto deadline = context->deadline();
  if (deadline == std::chrono::system_clock::time_point::max()) return std::nullopt;
  const auto left = deadline - std::chrono::system_clock::now();
  return t0 + std::chrono::duration_cast<Clock::duration>(left) -
         std::chrono::duration_cast<Clock::duration>(
             std::chrono::duration<double>(PlannerServiceImpl::kDeadlineMargin));
}

// The server's load as it answers (v1::kLoadTrailer), for clients that balance over servers.
void AddLoadTrailer(const WorkerPool& pool, grpc::CallbackServerContext* context) {
  context->AddTrailingMetadata(v1::kLoadTrailer, std::to_string(pool.admitted()) + "/" +
                                                     std::to_string(pool.capacity()) + "/" +
                                                     std::to_string(pool.workers()));
}

// The worker's reply as the call's answer: logged, counted, and for Plan the queue time added.
void Deliver(const worker::WorkerReply& reply, double queued_s, const std::string& name,
             Clock::time_point t0, RequestLog entry, Metrics* metrics, const WorkerPool& pool,
             CallReactor* reactor, grpc::CallbackServerContext* context,
             grpc::ByteBuffer* response) {
  const auto code = static_cast<grpc::StatusCode>(reply.code());
  entry.code = CodeName(code);
  entry.message = code == grpc::StatusCode::OK ? "" : reply.message();
  entry.outcome = reply.outcome();
  entry.iterations = reply.iterations();
  entry.queued_s = queued_s;
  entry.worker_s = reply.total_s();
  entry.objectives_s = reply.objectives_s();
  entry.warm_start_s = reply.warm_start_s();
  entry.optimization_s = reply.optimization_s();
  entry.evaluation_s = reply.evaluation_s();
  entry.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  metrics->Worked(name, reply, queued_s);
  metrics->Answered(name, entry.code.c_str(), entry.total_s);
  LogRequest(entry);
  AddLoadTrailer(pool, context);
  if (code != grpc::StatusCode::OK) {
    if (reply.missing_size() > 0) {
      context->AddTrailingMetadata(v1::kMissingCloudsTrailer,
                                   JoinFields({reply.missing().begin(), reply.missing().end()}));
    }
    reactor->Finish(grpc::Status(code, reply.message()));
    return;
  }
  std::string bytes = reply.response();
  if (name == "Plan") {
    // The worker cannot know how long the plan waited for it: the front end adds
    // timings.queued by appending a fragment, which protobuf's parsing merges into the
    // worker's message (sub-messages merge, the scalar is set), without re-encoding it.
    v1::PlanResponse queued;
    queued.mutable_timings()->set_queued(queued_s);
    bytes += queued.SerializeAsString();
  }
  grpc::Slice slice(bytes);
  *response = grpc::ByteBuffer(&slice, 1);
  reactor->Finish(grpc::Status::OK);
}

}  // namespace

const char* PlannerServiceImpl::Refusal(grpc::CallbackServerContext* context,
                                        const std::string& name, RequestLog* entry,
                                        grpc::Status* status) const {
  if (draining_) {
    *status = {grpc::StatusCode::UNAVAILABLE, "the server is shutting down"};
    return "shutting_down";
  }
  if (!ready_) {
    *status = {grpc::StatusCode::UNAVAILABLE, "the server is warming up"};
    return "not_ready";
  }
  if (policy_ != nullptr) {
    const std::vector<std::string> ids = Identities(context->auth_context().get());
    entry->identity = Join(ids);
    const bool allowed = policy_->Allows(name, ids);
    metrics_->AuthzDecision(name, allowed);
    if (!allowed) {
      *status = {grpc::StatusCode::PERMISSION_DENIED,
                 "the client certificate (" +
                     (ids.empty() ? std::string("none verified") : entry->identity) +
                     ") is not allowed to call " + name + " by this server's --authz-policy"};
      return "permission_denied";
    }
  }
  // Shed load before any work: at capacity, parsing and validating a request that will be
  // refused anyway would only slow the refusals (and the answers of the calls being served).
  // So a request that is both invalid and over capacity is told RESOURCE_EXHAUSTED; retried
  // later, it gets its INVALID_ARGUMENT.
  if (pool_->Full()) {
    *status = AtCapacity();
    return "capacity";
  }
  return nullptr;
}

grpc::ServerUnaryReactor* PlannerServiceImpl::Handle(worker::WorkerRequest::Method method,
                                                     grpc::CallbackServerContext* context,
                                                     const grpc::ByteBuffer* request,
                                                     grpc::ByteBuffer* response) {
  const Clock::time_point t0 = Clock::now();
  // Before anything can fail: every answer, errors too, says which build gave it.
  static const std::string version = program::VersionTag();
  context->AddInitialMetadata(v1::kServerVersionHeader, version);
  const std::uint64_t id = next_id_++;
  auto* reactor = new CallReactor(pool_, id);
  const std::string name = MethodName(method);
  RequestLog entry;
  entry.id = id;
  entry.method = name;
  entry.peer = context->peer();
  entry.bytes = request->Length();
  metrics_->Received(request->Length());
  auto finish_now = [&](const grpc::Status& status, const char* reason) {
    entry.code = CodeName(status.error_code());
    entry.message = status.error_message();
    entry.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (reason != nullptr) metrics_->Rejected(reason);
    metrics_->Answered(name, entry.code.c_str(), entry.total_s);
    LogRequest(entry);
    if (ready_ && !draining_) AddLoadTrailer(*pool_, context);
    reactor->Finish(status);
    return reactor;
  };
  grpc::Status refused;
  if (const char* reason = Refusal(context, name, &entry, &refused)) {
    return finish_now(refused, reason);
  }
  std::string bytes = Flatten(*request);
  Checked request_facts;
  const grpc::Status checked = CheckRequest(method, bytes, limits_, &request_facts);
  entry.points = request_facts.points;
  entry.budget_s = request_facts.budget;
  if (!checked.ok()) {
    const bool too_large = checked.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED;
    return finish_now(checked, too_large ? "too_large" : "invalid");
  }
  metrics_->Points(request_facts.points);
  auto job = std::make_unique<Job>();
  job->id = id;
  job->method = method;
  job->request = std::move(bytes);
  job->time_budget = request_facts.budget;
  job->needs = request_facts.needs;
  job->delta = request_facts.delta;
  job->cancelled = reactor->cancelled();
  job->stop_at = StopAt(context, t0);
  if (job->stop_at && *job->stop_at <= Clock::now()) {
    return finish_now({grpc::StatusCode::DEADLINE_EXCEEDED,
                       "the call's deadline leaves no time to work (margin 20 ms)"},
                      nullptr);
  }
  job->done = [reactor, context, response, entry, name, t0, metrics = metrics_, pool = pool_](
                  const worker::WorkerReply& reply, double queued_s) {
    Deliver(reply, queued_s, name, t0, entry, metrics, *pool, reactor, context, response);
  };
  std::vector<std::string> missing;
  switch (pool_->Submit(std::move(job), &missing)) {
    case WorkerPool::Admit::kAccepted:
      break;
    case WorkerPool::Admit::kFull:
      return finish_now(AtCapacity(), "capacity");
    case WorkerPool::Admit::kStopped:
      return finish_now({grpc::StatusCode::UNAVAILABLE, "the server is shutting down"},
                        "shutting_down");
    case WorkerPool::Admit::kMissing:
      metrics_->MapMisses(static_cast<int>(missing.size()));
      context->AddTrailingMetadata(v1::kMissingCloudsTrailer, JoinFields(missing));
      return finish_now(
          CloudsNotHeld(missing, request_facts.delta, "this server does not hold the cloud"),
          nullptr);
  }
  return reactor;  // the job may already be answered: neither it nor the context is touched here
}

}  // namespace aquavis::service

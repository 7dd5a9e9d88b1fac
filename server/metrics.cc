#include "metrics.h"

#include "aquavis/program/build_info.h"

namespace aquavis::service {
namespace {

const prometheus::Histogram::BucketBoundaries& TimeBuckets() {
  static const prometheus::Histogram::BucketBoundaries b = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60};
  return b;
}

}  // namespace

Metrics::Metrics() : registry_(std::make_shared<prometheus::Registry>()) {
  auto& r = *registry_;
  requests_ = &prometheus::BuildCounter()
                   .Name("aquavis_requests_total")
                   .Help("Calls answered, by method and gRPC status code")
                   .Register(r);
  duration_ = &prometheus::BuildHistogram()
                   .Name("aquavis_request_duration_seconds")
                   .Help("Time from receipt to answer, by method")
                   .Register(r);
  stage_ = &prometheus::BuildHistogram()
                .Name("aquavis_stage_duration_seconds")
                .Help("Planning time per stage (objectives, warm_start, optimization, evaluation)")
                .Register(r);
  queue_wait_ = &prometheus::BuildHistogram()
                     .Name("aquavis_queue_wait_seconds")
                     .Help("Time calls waited for a solver worker")
                     .Register(r)
                     .Add({}, TimeBuckets());
  in_flight_ = &prometheus::BuildGauge()
                    .Name("aquavis_in_flight_requests")
                    .Help("Calls running on a solver worker")
                    .Register(r)
                    .Add({});
  queued_ = &prometheus::BuildGauge()
                 .Name("aquavis_queued_requests")
                 .Help("Calls waiting for a solver worker")
                 .Register(r)
                 .Add({});
  points_ = &prometheus::BuildCounter()
                 .Name("aquavis_points_received_total")
                 .Help("Points over all clouds of accepted calls")
                 .Register(r)
                 .Add({});
  bytes_ = &prometheus::BuildCounter()
                .Name("aquavis_received_bytes_total")
                .Help("Request message bytes received")
                .Register(r)
                .Add({});
  objectives_ = &prometheus::BuildCounter()
                     .Name("aquavis_objectives_extracted_total")
                     .Help("Cluster centroids extracted by DBSCAN")
                     .Register(r)
                     .Add({});
  m_ = &prometheus::BuildHistogram()
            .Name("aquavis_visibility_ratio")
            .Help("M (fraction of states seeing an objective) of answered plans and evaluations")
            .Register(r)
            .Add({}, prometheus::Histogram::BucketBoundaries{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8,
                                                             0.9, 0.95, 1.0});
  iterations_ =
      &prometheus::BuildHistogram()
           .Name("aquavis_solver_iterations")
           .Help("Ipopt iterations per plan, over all initializations")
           .Register(r)
           .Add({}, prometheus::Histogram::BucketBoundaries{5, 10, 20, 50, 100, 200, 500, 1000});
  outcomes_ = &prometheus::BuildCounter()
                   .Name("aquavis_plan_outcomes_total")
                   .Help("Answered plans by outcome (CONVERGED, NO_SAFE_TRAJECTORY, ...)")
                   .Register(r);
  rejected_ = &prometheus::BuildCounter()
                   .Name("aquavis_rejected_requests_total")
                   .Help("Calls refused before planning, by reason")
                   .Register(r);
  restarts_ = &prometheus::BuildCounter()
                   .Name("aquavis_worker_restarts_total")
                   .Help(
                       "Solver worker processes replaced, by reason: died_running (during a "
                       "call), died_idle (between calls, or before accepting one), hung "
                       "(killed past its budget plus the hang margin)")
                   .Register(r);
  for (const char* reason : {"died_running", "died_idle", "hung"}) {
    restarts_->Add({{"reason", reason}});  // exported at 0 from the start
  }
  authz_ = &prometheus::BuildCounter()
                .Name("aquavis_authz_decisions_total")
                .Help("Calls checked against --authz-policy, by method and decision (allow, deny)")
                .Register(r);
  retries_ = &prometheus::BuildCounter()
                  .Name("aquavis_worker_retries_total")
                  .Help(
                      "Calls sent again to a fresh worker because theirs died before "
                      "accepting them")
                  .Register(r)
                  .Add({});
  const program::BuildInfo& b = program::GetBuildInfo();
  prometheus::BuildGauge()
      .Name("aquavis_build_info")
      .Help("Always 1; the labels say which build this server is")
      .Register(r)
      .Add({{"version", b.version}, {"revision", b.revision}, {"grpc", b.grpc}, {"ipopt", b.ipopt}})
      .Set(1);
  workers_ = &prometheus::BuildGauge()
                  .Name("aquavis_workers")
                  .Help("Configured solver worker processes")
                  .Register(r)
                  .Add({});
}

void Metrics::Answered(const std::string& method, const char* code, double seconds) {
  requests_->Add({{"method", method}, {"code", code}}).Increment();
  duration_->Add({{"method", method}}, TimeBuckets()).Observe(seconds);
}

void Metrics::Worked(const std::string& method, const worker::WorkerReply& reply, double queued_s) {
  queue_wait_->Observe(queued_s);
  objectives_->Increment(reply.objectives());
  if (reply.has_m()) m_->Observe(reply.m());
  if (method == "Plan") {
    if (!reply.outcome().empty()) outcomes_->Add({{"outcome", reply.outcome()}}).Increment();
    iterations_->Observe(reply.iterations());
    stage_->Add({{"stage", "objectives"}}, TimeBuckets()).Observe(reply.objectives_s());
    stage_->Add({{"stage", "warm_start"}}, TimeBuckets()).Observe(reply.warm_start_s());
    stage_->Add({{"stage", "optimization"}}, TimeBuckets()).Observe(reply.optimization_s());
    stage_->Add({{"stage", "evaluation"}}, TimeBuckets()).Observe(reply.evaluation_s());
  }
}

void Metrics::Rejected(const std::string& reason) {
  rejected_->Add({{"reason", reason}}).Increment();
}
void Metrics::Received(std::size_t bytes) { bytes_->Increment(static_cast<double>(bytes)); }
void Metrics::Points(std::size_t points) { points_->Increment(static_cast<double>(points)); }
void Metrics::SetInFlight(int n) { in_flight_->Set(n); }
void Metrics::SetQueued(int n) { queued_->Set(n); }
void Metrics::WorkerRestarted(const char* reason) {
  restarts_->Add({{"reason", reason}}).Increment();
}
void Metrics::WorkerRetry() { retries_->Increment(); }
void Metrics::AuthzDecision(const std::string& method, bool allowed) {
  authz_->Add({{"method", method}, {"decision", allowed ? "allow" : "deny"}}).Increment();
}
void Metrics::SetWorkers(int n) { workers_->Set(n); }

}  // namespace aquavis::service

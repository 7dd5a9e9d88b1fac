#include "metrics.h"

#include "aquavis/program/build_info.h"

namespace aquavis::service {
namespace {

const prometheus::Histogram::BucketBoundaries& TimeBuckets() {
  static const prometheus::Histogram::BucketBoundaries b = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60};
  return b;
}

prometheus::Family<prometheus::Counter>& Counters(prometheus::Registry& r, const char* name,
                                                  const char* help) {
  return prometheus::BuildCounter().Name(name).Help(help).Register(r);
}
prometheus::Family<prometheus::Gauge>& Gauges(prometheus::Registry& r, const char* name,
                                              const char* help) {
  return prometheus::BuildGauge().Name(name).Help(help).Register(r);
}
prometheus::Family<prometheus::Histogram>& Histograms(prometheus::Registry& r, const char* name,
                                                      const char* help) {
  return prometheus::BuildHistogram().Name(name).Help(help).Register(r);
}

}  // namespace

Metrics::Metrics() : registry_(std::make_shared<prometheus::Registry>()) {
  auto& r = *registry_;
  requests_ =
      &Counters(r, "aquavis_requests_total", "Calls answered, by method and gRPC status code");
  duration_ =
      &Histograms(r, "aquavis_request_duration_seconds", "Time from receipt to answer, by method");
  stage_ =
      &Histograms(r, "aquavis_stage_duration_seconds",
                  "Planning time per stage (objectives, warm_start, optimization, evaluation)");
  queue_wait_ =
      &Histograms(r, "aquavis_queue_wait_seconds", "Time calls waited for a solver worker")
           .Add({}, TimeBuckets());
  in_flight_ = &Gauges(r, "aquavis_in_flight_requests", "Calls running on a solver worker").Add({});
  queued_ = &Gauges(r, "aquavis_queued_requests", "Calls waiting for a solver worker").Add({});
  points_ =
      &Counters(r, "aquavis_points_received_total", "Points over all clouds of accepted calls")
           .Add({});
  bytes_ = &Counters(r, "aquavis_received_bytes_total", "Request message bytes received").Add({});
  objectives_ =
      &Counters(r, "aquavis_objectives_extracted_total", "Cluster centroids extracted by DBSCAN")
           .Add({});
  m_ = &Histograms(r, "aquavis_visibility_ratio",
                   "M (fraction of states seeing an objective) of answered plans and evaluations")
            .Add({}, prometheus::Histogram::BucketBoundaries{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8,
                                                             0.9, 0.95, 1.0});
  iterations_ =
      &Histograms(r, "aquavis_solver_iterations",
                  "Ipopt iterations per plan, over all initializations")
           .Add({}, prometheus::Histogram::BucketBoundaries{5, 10, 20, 50, 100, 200, 500, 1000});
  outcomes_ = &Counters(r, "aquavis_plan_outcomes_total",
                        "Answered plans by outcome (CONVERGED, NO_SAFE_TRAJECTORY, ...)");
  rejected_ =
      &Counters(r, "aquavis_rejected_requests_total", "Calls refused before planning, by reason");
  authz_ = &Counters(r, "aquavis_authz_decisions_total",
                     "Calls checked against --authz-policy, by method and decision (allow, deny)");
  RegisterWorkerMetrics(r);
  const program::BuildInfo& b = program::GetBuildInfo();
  Gauges(r, "aquavis_build_info", "Always 1; the labels say which build this server is")
      .Add({{"version", b.version}, {"revision", b.revision}, {"grpc", b.grpc}, {"ipopt", b.ipopt}})
      .Set(1);
}

void Metrics::RegisterWorkerMetrics(prometheus::Registry& r) {
  restarts_ = &Counters(r, "aquavis_worker_restarts_total",
                        "Solver worker processes replaced, by reason: died_running (during a "
                        "call), died_idle (between calls, or before accepting one), hung "
                        "(killed past its budget plus the hang margin)");
  for (const char* reason : {"died_running", "died_idle", "hung"}) {
    restarts_->Add({{"reason", reason}});  // exported at 0 from the start
  }
  retries_ = &Counters(r, "aquavis_worker_retries_total",
                       "Calls sent again to a fresh worker because theirs died before accepting "
                       "them")
                  .Add({});
  workers_ = &Gauges(r, "aquavis_workers", "Configured solver worker processes").Add({});
  auto& lookups = Counters(r, "aquavis_map_cache_lookups_total",
                           "Clouds named by digest, by result: hit (a worker held it), miss "
                           "(answered NOT_FOUND; the client sends the cloud)");
  map_hits_ = &lookups.Add({{"result", "hit"}});
  map_misses_ = &lookups.Add({{"result", "miss"}});
  map_insertions_ = &Counters(r, "aquavis_map_cache_insertions_total",
                              "Clouds sent with their digest and kept by a worker's map cache")
                         .Add({});
  map_evictions_ = &Counters(r, "aquavis_map_cache_evictions_total",
                             "Clouds dropped from a worker's map cache to stay within "
                             "--map-cache-bytes")
                        .Add({});
  map_bytes_ = &Gauges(r, "aquavis_map_cache_bytes",
                       "Bytes held over every solver worker's map cache (points and memos)")
                    .Add({});
}

void Metrics::MapMisses(int clouds) { map_misses_->Increment(clouds); }

void Metrics::SetCacheBytes(int slot, double bytes) {
  std::lock_guard<std::mutex> lock(cache_mu_);
  if (slot < 0) return;
  if (cache_bytes_.size() <= static_cast<std::size_t>(slot)) cache_bytes_.resize(slot + 1, 0);
  cache_bytes_[slot] = bytes;
  double total = 0;
  for (double b : cache_bytes_) total += b;
  map_bytes_->Set(total);
}

void Metrics::Answered(const std::string& method, const char* code, double seconds) {
  requests_->Add({{"method", method}, {"code", code}}).Increment();
  duration_->Add({{"method", method}}, TimeBuckets()).Observe(seconds);
}

void Metrics::Worked(const std::string& method, const worker::WorkerReply& reply, double queued_s) {
  queue_wait_->Observe(queued_s);
  objectives_->Increment(reply.objectives());
  map_hits_->Increment(reply.map_hits());
  map_misses_->Increment(reply.map_misses());
  map_insertions_->Increment(reply.cached_size());
  map_evictions_->Increment(reply.evicted_size());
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

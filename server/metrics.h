// Prometheus metrics of the service (prometheus-cpp), exposed on their own port. Names follow the
// Prometheus conventions (aquavis_ prefix, _total counters, _seconds and _bytes units); every
// label has a bounded set of values (method: 3, code: gRPC's 17, stage: 4, reason: 6 rejection and
// 3 restart reasons, outcome: the planner's outcomes).
//
//   aquavis_requests_total{method,code}              calls answered
//   aquavis_request_duration_seconds{method}         histogram, receipt to answer
//   aquavis_stage_duration_seconds{stage}            histogram: objectives, warm_start,
//                                                    optimization, evaluation (Plan only)
//   aquavis_queue_wait_seconds                       histogram, waiting for a worker
//   aquavis_in_flight_requests                       gauge, calls running on a worker
//   aquavis_queued_requests                          gauge, calls waiting for a worker
//   aquavis_points_received_total                    points over all clouds of accepted calls
//   aquavis_received_bytes_total                     request bytes of every call
//   aquavis_objectives_extracted_total               DBSCAN centroids (Plan, ExtractObjectives)
//   aquavis_visibility_ratio                         histogram of M of answered plans/evaluations
//                                                    (a ratio in [0, 1]; was aquavis_visibility_m
//                                                    before 0.1.0, which read as metres)
//   aquavis_solver_iterations                        histogram of Ipopt iterations per plan
//   aquavis_plan_outcomes_total{outcome}             answered plans by PlanResponse.Outcome
//   aquavis_rejected_requests_total{reason}          capacity, too_large, invalid, shutting_down,
//                                                    not_ready, permission_denied
//   aquavis_authz_decisions_total{method,decision}   --authz-policy: allow or deny
//   aquavis_worker_restarts_total{reason}            solver workers replaced: died_running,
//                                                    died_idle, hung
//   aquavis_worker_retries_total                     calls re-sent because their worker died
//                                                    before accepting them
//   aquavis_workers                                  gauge, configured solver workers
//   aquavis_map_cache_lookups_total{result}          clouds named by digest: hit (a worker held
//                                                    it), miss (NOT_FOUND: sent again)
//   aquavis_map_cache_insertions_total               clouds kept by a worker's map cache
//   aquavis_map_cache_evictions_total                clouds dropped to stay within the bound
//   aquavis_map_cache_bytes                          gauge, bytes held over every worker's cache
//   aquavis_build_info{version,revision,grpc,ipopt}  always 1 (Prometheus's build-info idiom)
#pragma once

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "worker.pb.h"

namespace aquavis::service {

class Metrics {
 public:
  Metrics();
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

  void Answered(const std::string& method, const char* code, double seconds);
  void Worked(const std::string& method, const worker::WorkerReply& reply, double queued_s);
  void Rejected(const std::string& reason);
  void Received(std::size_t bytes);
  void Points(std::size_t points);
  void SetInFlight(int n);
  void SetQueued(int n);
  void AuthzDecision(const std::string& method, bool allowed);
  void WorkerRestarted(const char* reason);  ///< died_running, died_idle or hung
  void WorkerRetry();
  void SetWorkers(int n);
  /// A call answered NOT_FOUND before reaching a worker: `clouds` named and held by none.
  void MapMisses(int clouds);
  /// Slot `slot`'s cache holds `bytes` now (the gauge is the sum over slots).
  void SetCacheBytes(int slot, double bytes);

 private:
  void RegisterWorkerMetrics(prometheus::Registry& r);

  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* duration_;
  prometheus::Family<prometheus::Histogram>* stage_;
  prometheus::Family<prometheus::Counter>* outcomes_;
  prometheus::Histogram* queue_wait_;
  prometheus::Gauge* in_flight_;
  prometheus::Gauge* queued_;
  prometheus::Counter* points_;
  prometheus::Counter* bytes_;
  prometheus::Counter* objectives_;
  prometheus::Histogram* m_;
  prometheus::Histogram* iterations_;
  prometheus::Family<prometheus::Counter>* rejected_;
  prometheus::Family<prometheus::Counter>* restarts_;
  prometheus::Family<prometheus::Counter>* authz_;
  prometheus::Counter* retries_;
  prometheus::Gauge* workers_;
  prometheus::Counter* map_hits_;
  prometheus::Counter* map_misses_;
  prometheus::Counter* map_insertions_;
  prometheus::Counter* map_evictions_;
  prometheus::Gauge* map_bytes_;
  std::mutex cache_mu_;
  std::vector<double> cache_bytes_;  // per slot
};

}  // namespace aquavis::service

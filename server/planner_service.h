// aquavis.v1.PlannerService on gRPC's callback API with raw (byte) messages: the bytes are parsed
// here, so that unparseable requests are INVALID_ARGUMENT like any other bad input, and handed
// to a solver worker unchanged. A call is validated on arrival (translation to planner types,
// convert.h), admitted or refused at once (WorkerPool), and answered when its worker replies.
// Cancellation and deadlines reach the worker through the reactor's OnCancel.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "aquavis/convert/convert.h"
#include "aquavis/v1/planner_service.grpc.pb.h"
#include "authz_policy.h"
#include "metrics.h"
#include "request_log.h"
#include "worker_pool.h"

namespace aquavis::service {

using RawPlannerService = v1::PlannerService::WithRawCallbackMethod_Plan<
    v1::PlannerService::WithRawCallbackMethod_ExtractObjectives<
        v1::PlannerService::WithRawCallbackMethod_EvaluateTrajectory<v1::PlannerService::Service>>>;

class PlannerServiceImpl final : public RawPlannerService {
 public:
  /// Plans stop this long before the call's deadline, so the answer is out before it passes.
  static constexpr double kDeadlineMargin = 0.02;

  /// `policy` (may be null: no authorization) must outlive the service.
  PlannerServiceImpl(WorkerPool* pool, Metrics* metrics, convert::Limits limits,
                     const AuthzPolicy* policy = nullptr);

  /// Until ready, calls get UNAVAILABLE ("warming up"); once draining, UNAVAILABLE ("shutting
  /// down").
  void SetReady(bool ready) { ready_ = ready; }
  void SetDraining(bool draining) { draining_ = draining; }

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context,
                                 const grpc::ByteBuffer* request,
                                 grpc::ByteBuffer* response) override;
  grpc::ServerUnaryReactor* ExtractObjectives(grpc::CallbackServerContext* context,
                                              const grpc::ByteBuffer* request,
                                              grpc::ByteBuffer* response) override;
  grpc::ServerUnaryReactor* EvaluateTrajectory(grpc::CallbackServerContext* context,
                                               const grpc::ByteBuffer* request,
                                               grpc::ByteBuffer* response) override;

 private:
  grpc::ServerUnaryReactor* Handle(worker::WorkerRequest::Method method,
                                   grpc::CallbackServerContext* context,
                                   const grpc::ByteBuffer* request, grpc::ByteBuffer* response);
  grpc::Status AtCapacity() const;  // the one RESOURCE_EXHAUSTED text for a full pool
  /// Why a call is refused before its bytes are read (draining, warming up, the authorization
  /// policy, a full pool): the rejection reason with `*status` set, or nullptr to go on.
  const char* Refusal(grpc::CallbackServerContext* context, const std::string& method,
                      RequestLog* entry, grpc::Status* status) const;

  WorkerPool* pool_;
  Metrics* metrics_;
  convert::Limits limits_;
  const AuthzPolicy* policy_;
  std::atomic<bool> ready_{false};
  std::atomic<bool> draining_{false};
  std::atomic<std::uint64_t> next_id_{1};
};

}  // namespace aquavis::service

#include "status_mapping.h"

namespace aquavis::service {

grpc::StatusCode ToGrpcCode(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return grpc::StatusCode::OK;
    case StatusCode::kInvalidArgument:
      return grpc::StatusCode::INVALID_ARGUMENT;
    case StatusCode::kFailedPrecondition:
      return grpc::StatusCode::FAILED_PRECONDITION;
    case StatusCode::kResourceExhausted:
      return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case StatusCode::kInternal:
      return grpc::StatusCode::INTERNAL;
    case StatusCode::kCancelled:
      return grpc::StatusCode::CANCELLED;
  }
  return grpc::StatusCode::INTERNAL;
}

grpc::Status ToGrpc(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return {ToGrpcCode(status.code()), status.message()};
}

grpc::Status CloudsNotHeld(const std::vector<std::string>& missing, bool delta,
                           const std::string& why) {
  const std::string& first = missing.front();
  const std::string field = first == "feature_cloud" ? "scene.feature_cloud_digest"
                            : delta                  ? "scene.obstacle_cloud_delta.base_digest"
                                                     : "scene.obstacle_cloud_digest";
  return {grpc::StatusCode::NOT_FOUND,
          field + ": " + why + "; send scene." + first + " with its digest"};
}

grpc::Status PlanCallStatus(const PlanResult& r, bool deadline_binding) {
  switch (r.outcome) {
    case PlanOutcome::kInvalidInput:  // invalid, or over a cost limit (RESOURCE_EXHAUSTED)
      return ToGrpc(r.status.ok() ? Status::InvalidArgument("request", r.reason) : r.status);
    case PlanOutcome::kStartInCollision:
    case PlanOutcome::kGoalInCollision:
      return {grpc::StatusCode::FAILED_PRECONDITION, r.reason};
    default:
      break;
  }
  switch (r.stop) {
    case StopReason::kCancelled:
      return {grpc::StatusCode::CANCELLED, "cancelled by the client"};
    case StopReason::kShutdown:
      return {grpc::StatusCode::UNAVAILABLE, "the server is shutting down"};
    case StopReason::kDeadline:
      if (deadline_binding) {
        return {grpc::StatusCode::DEADLINE_EXCEEDED,
                "the call's deadline passed before the plan completed (ask for a time_budget "
                "below the deadline to get the best trajectory found in time)"};
      }
      break;
    case StopReason::kNone:
      break;
  }
  return grpc::Status::OK;
}

}  // namespace aquavis::service

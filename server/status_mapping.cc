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
  }
  return grpc::StatusCode::INTERNAL;
}

grpc::Status ToGrpc(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return {ToGrpcCode(status.code()), status.message()};
}

grpc::Status PlanCallStatus(const PlanResult& r, bool deadline_binding) {
  switch (r.outcome) {
    case PlanOutcome::kInvalidInput:
      return {grpc::StatusCode::INVALID_ARGUMENT, r.status.message()};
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

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "UNKNOWN";
  }
}

}  // namespace aquavis::service

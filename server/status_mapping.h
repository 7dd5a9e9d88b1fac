// The one place where planner statuses and plan outcomes become gRPC status codes (the rules are
// the ones documented at the top of proto/aquavis/v1/planner_service.proto).
#pragma once

#include <grpcpp/support/status.h>

#include <string>
#include <vector>

#include "aquavis/planner/planner.h"
#include "aquavis/status/status.h"
#include "aquavis/v1/status_names.h"

namespace aquavis::service {

grpc::StatusCode ToGrpcCode(StatusCode code);
grpc::Status ToGrpc(const Status& status);

/// How a finished plan is answered: OK (with the response) unless its outcome or stop is a call
/// error. `deadline_binding`: the call's deadline, not the plan's own budget, set its stop time.
///   kInvalidInput                     -> INVALID_ARGUMENT, the field and reason
///   kStartInCollision, kGoalInCollision -> FAILED_PRECONDITION, the reason
///   stopped: cancelled                -> CANCELLED
///   stopped: shutdown                 -> UNAVAILABLE
///   stopped: deadline, deadline_binding -> DEADLINE_EXCEEDED
///   anything else (safe or NO_SAFE_TRAJECTORY, the budget's TIME_LIMIT_SAFE) -> OK
grpc::Status PlanCallStatus(const PlanResult& result, bool deadline_binding);

/// NOT_FOUND for clouds named by digest that are not held (planner_service.proto): the message
/// names the first missing cloud's digest field (the delta's base_digest when `delta`), says
/// `why`, and asks for the cloud; `missing` (non-empty) are the fields to send, as the
/// "aquavis-missing-clouds" trailer lists them.
grpc::Status CloudsNotHeld(const std::vector<std::string>& missing, bool delta,
                           const std::string& why);

/// Upper-case code name ("OK", "INVALID_ARGUMENT", ...), for logs and metric labels.
using v1::CodeName;

}  // namespace aquavis::service

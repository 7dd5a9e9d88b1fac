// gRPC status code names as gRPC spells them ("DEADLINE_EXCEEDED"), for logs and messages on
// both sides of the wire (the server's request log, the CLI's errors, the simulator's reports).
#pragma once

#include <grpcpp/support/status.h>

namespace aquavis::v1 {

/// The code's name; "UNKNOWN" for a value gRPC does not define.
const char* CodeName(grpc::StatusCode code);

}  // namespace aquavis::v1

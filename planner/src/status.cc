#include "aquavis/planner/status.h"

#include <cstdio>
#include <cstdlib>

namespace aquavis {

const char* ToString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kFailedPrecondition:
      return "failed_precondition";
    case StatusCode::kResourceExhausted:
      return "resource_exhausted";
    case StatusCode::kInternal:
      return "internal";
    case StatusCode::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(aquavis::ToString(code_)) + ": " + message_;
}

void AbortOnBadStatusOrAccess(const Status& status) {
  // Reading the value of an error is a programming error in the caller; fail loudly.
  std::fprintf(stderr, "aquavis: value() of a StatusOr holding %s\n", status.ToString().c_str());
  std::abort();
}

}  // namespace aquavis

#include "aquavis/planner/status.h"

#include <cstdio>
#include <cstdlib>

namespace aquavis {

const char* ToString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "OK";
    case StatusCode::kInvalidArgument:
      return "INVALID_ARGUMENT";
    case StatusCode::kFailedPrecondition:
      return "FAILED_PRECONDITION";
    case StatusCode::kResourceExhausted:
      return "RESOURCE_EXHAUSTED";
    case StatusCode::kInternal:
      return "INTERNAL";
    case StatusCode::kCancelled:
      return "CANCELLED";
  }
  return "UNKNOWN";
}

std::string Status::ToString() const {
  if (ok()) return "OK";
  return std::string(aquavis::ToString(code_)) + ": " + message_;
}

void AbortOnBadStatusOrAccess(const Status& status) {
  // Reading the value of an error is a programming error in the caller; fail loudly.
  std::fprintf(stderr, "aquavis: value() of a StatusOr holding %s\n", status.ToString().c_str());
  std::abort();
}

}  // namespace aquavis

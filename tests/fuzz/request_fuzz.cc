// Fuzz target: request bytes as the service receives them -> protobuf parse -> validation and
// translation (convert.h) -> the worker's handling of the job (worker.h), for the three methods.
// The first byte picks the method; the rest is the serialized aquavis.v1 request.
//
// Plan requests stop at the validated planner types (a solve costs tens of milliseconds, which
// would starve the search); extraction and evaluation run whole, as in a worker. Properties: no
// crash or sanitizer report; every error names a field ("field: reason"); an answer is OK exactly
// when it carries a response that parses.
#include <cstdint>
#include <string>

#include "aquavis/convert/convert.h"
#include "fuzz_check.h"
#include "worker.h"

namespace {

namespace v1 = aquavis::v1;
using aquavis::convert::Limits;

// Small limits keep one input cheap; the limits' own checks are part of what is fuzzed.
Limits FuzzLimits() {
  Limits l;
  l.max_points = 20000;
  l.default_budget = 0.5;
  l.max_budget = 1.0;
  return l;
}

void CheckError(const aquavis::Status& s) {
  if (s.ok()) return;
  const std::string& m = s.message();
  AQUAVIS_FUZZ_CHECK(!m.empty() && m.find(": ") != std::string::npos,
                     "an error without 'field: reason': '%s'", m.c_str());
}

template <typename Response>
void CheckReply(const aquavis::worker::WorkerReply& reply) {
  if (reply.code() == 0) {
    Response r;
    AQUAVIS_FUZZ_CHECK(r.ParseFromString(reply.response()), "an OK reply without a response");
  } else {
    AQUAVIS_FUZZ_CHECK(reply.response().empty(), "an error reply with a response");
    AQUAVIS_FUZZ_CHECK(!reply.message().empty(), "an error reply without a message");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  aquavis::worker::WorkerRequest job;
  job.set_id(1);
  job.set_request(bytes);
  switch (data[0] % 3) {
    case 0: {
      v1::PlanRequest in;
      if (!in.ParseFromString(bytes)) return 0;
      const auto req = aquavis::convert::FromProto(in, FuzzLimits());
      CheckError(req.status());
      if (req.ok()) CheckError(req->request().Validate());
      break;
    }
    case 1: {
      job.set_method(aquavis::worker::WorkerRequest::EXTRACT_OBJECTIVES);
      CheckReply<v1::ExtractObjectivesResponse>(aquavis::service::HandleJob(job, nullptr));
      break;
    }
    default: {
      job.set_method(aquavis::worker::WorkerRequest::EVALUATE_TRAJECTORY);
      v1::EvaluateTrajectoryRequest in;
      if (!in.ParseFromString(bytes)) return 0;
      const auto call = aquavis::convert::FromProto(in, FuzzLimits());
      CheckError(call.status());
      if (!call.ok()) return 0;
      CheckReply<v1::EvaluateTrajectoryResponse>(aquavis::service::HandleJob(job, nullptr));
      break;
    }
  }
  return 0;
}

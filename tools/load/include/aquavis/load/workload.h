// What aquavis-load sends: one request of one of the three PlannerService methods, serialized
// once (every call sends the same bytes, so the client's own cost per call stays small and the
// figures are the server's).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "aquavis/status/status.h"

namespace aquavis::load {

enum class Method { kPlan, kExtractObjectives, kEvaluateTrajectory };

/// "Plan", "ExtractObjectives", "EvaluateTrajectory" (the RPC names).
const char* ToString(Method method);
/// The gRPC method path, e.g. "/aquavis.v1.PlannerService/Plan".
std::string MethodPath(Method method);
/// "plan", "extract", "evaluate" (the --method values) to a Method; nullopt for another name.
std::optional<Method> ParseMethod(const std::string& name);

struct Workload {
  std::string name;         ///< the scenario's name or the request file's path
  std::string description;  ///< one line for the report
  Method method = Method::kPlan;
  std::string request;     ///< the serialized request message
  std::size_t points = 0;  ///< points over all the request's clouds
  /// The scenario's load when the command line gives none: open loop at this fraction of the
  /// calibrated capacity (the overload scenario: 2).
  std::optional<double> default_load;
};

/// Reads a request in protobuf JSON (as `aquavis plan --request` reads it). `method` unset: the
/// first of PlanRequest, ExtractObjectivesRequest, EvaluateTrajectoryRequest the file parses as
/// without unknown fields. Errors name `field` (the flag) and say why.
StatusOr<Workload> ReadWorkload(const std::string& field, const std::string& path,
                                std::optional<Method> method);

/// The same request as protobuf JSON (what --write-request writes).
StatusOr<std::string> WorkloadJson(const Workload& workload);

}  // namespace aquavis::load

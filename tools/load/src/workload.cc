#include "aquavis/load/workload.h"

#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "aquavis/v1/planner_service.grpc.pb.h"

namespace aquavis::load {
namespace {

std::unique_ptr<google::protobuf::Message> NewRequest(Method m) {
  switch (m) {
    case Method::kPlan:
      return std::make_unique<v1::PlanRequest>();
    case Method::kExtractObjectives:
      return std::make_unique<v1::ExtractObjectivesRequest>();
    case Method::kEvaluateTrajectory:
      return std::make_unique<v1::EvaluateTrajectoryRequest>();
  }
  return nullptr;
}

std::size_t CloudPoints(const v1::PointCloud& c) { return c.xyz().size() / 12; }

std::size_t Points(Method m, const google::protobuf::Message& msg) {
  if (m == Method::kExtractObjectives) {
    return CloudPoints(static_cast<const v1::ExtractObjectivesRequest&>(msg).features());
  }
  const v1::Scene& s = m == Method::kPlan
                           ? static_cast<const v1::PlanRequest&>(msg).scene()
                           : static_cast<const v1::EvaluateTrajectoryRequest&>(msg).scene();
  return CloudPoints(s.obstacle_cloud()) + CloudPoints(s.feature_cloud());
}

}  // namespace

const char* ToString(Method method) {
  switch (method) {
    case Method::kPlan:
      return "Plan";
    case Method::kExtractObjectives:
      return "ExtractObjectives";
    case Method::kEvaluateTrajectory:
      return "EvaluateTrajectory";
  }
  return "?";
}

std::string MethodPath(Method method) {
  return std::string("/") + v1::PlannerService::service_full_name() + "/" + ToString(method);
}

std::optional<Method> ParseMethod(const std::string& name) {
  if (name == "plan") return Method::kPlan;
  if (name == "extract") return Method::kExtractObjectives;
  if (name == "evaluate") return Method::kEvaluateTrajectory;
  return std::nullopt;
}

StatusOr<Workload> ReadWorkload(const std::string& field, const std::string& path,
                                std::optional<Method> method) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument(field, "cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string json = ss.str();
  std::string first_error;
  for (Method m : {Method::kPlan, Method::kExtractObjectives, Method::kEvaluateTrajectory}) {
    if (method && *method != m) continue;
    std::unique_ptr<google::protobuf::Message> msg = NewRequest(m);
    const auto st = google::protobuf::util::JsonStringToMessage(json, msg.get());
    if (!st.ok()) {
      if (first_error.empty()) first_error = std::string(st.message());
      continue;
    }
    Workload w;
    w.name = path;
    w.method = m;
    w.description = std::string(ToString(m)) + " request from " + path;
    w.points = Points(m, *msg);
    if (!msg->SerializeToString(&w.request)) return Status::Internal("cannot serialize");
    return w;
  }
  return Status::InvalidArgument(
      field, "'" + path + "' is not " +
                 (method ? std::string("a ") + ToString(*method) + "Request"
                         : std::string("a PlanRequest, ExtractObjectivesRequest or "
                                       "EvaluateTrajectoryRequest")) +
                 " in protobuf JSON: " + first_error);
}

StatusOr<std::string> WorkloadJson(const Workload& workload) {
  std::unique_ptr<google::protobuf::Message> msg = NewRequest(workload.method);
  if (!msg->ParseFromString(workload.request)) return Status::Internal("cannot parse request");
  google::protobuf::util::JsonPrintOptions p;
  p.add_whitespace = true;
  std::string json;
  const auto st = google::protobuf::util::MessageToJsonString(*msg, &json, p);
  if (!st.ok()) return Status::Internal(std::string(st.message()));
  return json;
}

}  // namespace aquavis::load

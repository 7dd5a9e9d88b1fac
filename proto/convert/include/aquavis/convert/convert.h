// Translation between the aquavis.v1 protobuf contract and the planner's types (the
// aquavis::proto_convert library: the server, the simulator, the benchmarks and the tools use it;
// it needs the planner's types and the generated code, nothing of the service).
//
// FromProto functions validate while they translate: every error names the request field in the
// proto's spelling (e.g. "options.states", "scene.obstacle_cloud.xyz") and the reason; the checks
// the planner itself makes (PlanRequest::Validate) run last, so both layers report the same
// messages for the same fields. Codes: kInvalidArgument, or kResourceExhausted for a request over
// the point limit. Defaults for absent fields are the ones documented in the .proto files.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/planner.h"
#include "aquavis/planner/prepared_cloud.h"
#include "aquavis/planner/trajectory_evaluator.h"
#include "aquavis/v1/planner_service.pb.h"

namespace aquavis::convert {

/// The server's defaults for the request limits (its flags' defaults; the proto comments quote
/// them). One value each: Limits, ServerOptions and the worker pool take them from here.
inline constexpr std::size_t kDefaultMaxPoints = 4000000;
inline constexpr double kDefaultBudget = 2.0;      ///< seconds
inline constexpr double kDefaultMaxBudget = 30.0;  ///< seconds
inline constexpr std::size_t kDefaultMaxTriangles = 200000;
inline constexpr std::size_t kDefaultMaxVoxels = 1000000;
inline constexpr std::size_t kDefaultMaxObjectives = 1000;
inline constexpr std::size_t kDefaultMaxTrajectoryStates = 10000;

/// What one request may ask for (the server's flags; docs/hardening.md derives the defaults from
/// measured bytes per unit). A request over any of them is refused RESOURCE_EXHAUSTED, naming
/// the limit, before any work starts.
struct Limits {
  std::size_t max_points = kDefaultMaxPoints;  ///< over all clouds of one request (--max-points)
  double default_budget = kDefaultBudget;      ///< seconds, when options.time_budget is absent
  double max_budget = kDefaultMaxBudget;       ///< seconds, caps every budget
  /// Mesh triangles over all obstacles (--max-triangles).
  std::size_t max_triangles = kDefaultMaxTriangles;
  /// Upper bound on the obstacle cloud's occupied voxels (scene_cost.h) (--max-voxels).
  std::size_t max_voxels = kDefaultMaxVoxels;
  /// Objectives a call may score against: memory capacity (Plan) or memory entries
  /// (EvaluateTrajectory), plus the listed ones (--max-objectives).
  std::size_t max_objectives = kDefaultMaxObjectives;
  /// States of an EvaluateTrajectory trajectory (Plan's options.states is at most 500).
  std::size_t max_trajectory_states = kDefaultMaxTrajectoryStates;

  /// No size limit, the budget fixed at `budget` seconds: for a worker, which runs what the front
  /// end has already checked against the server's limits.
  static Limits Unlimited(double budget);
};

/// Packed little-endian float32 x, y, z (12 bytes per point). `field` names the bytes field.
Status DecodeCloud(const std::string& field, const std::string& bytes, PointCloud* out);
std::string EncodeCloud(const PointCloud& cloud);
/// Points in a packed cloud (bytes / 12), without decoding.
inline std::size_t CloudPoints(const v1::PointCloud& c) { return c.xyz().size() / 12; }

/// Clouds a server resolved for a request's digests and delta (server/cloud_resolver.h), taken
/// instead of the request's own cloud bytes; null: the request's own. A scene that names a cloud
/// by reference (a digest without its bytes, or a delta) converted without the cloud is checked
/// without it, and its observations, which index that cloud's points, are left out: that is the
/// front end's check; the worker converts the request again with the cloud resolved.
struct ResolvedClouds {
  std::shared_ptr<const PreparedCloud> obstacles;
  std::shared_ptr<const PreparedCloud> features;
};

/// Boxes a CloudDelta may remove (types.proto).
inline constexpr int kMaxDeltaBoxes = 1000;
/// The length of a SHA-256 digest in a request, bytes.
inline constexpr std::size_t kDigestBytes = 32;

/// The scene's digest and delta fields: each digest 32 bytes; a delta with a 32-byte base, at
/// most kMaxDeltaBoxes finite boxes with min <= max, an added cloud of whole points, and no
/// obstacle_cloud beside it. Errors name the field ("scene.obstacle_cloud_delta.removed[2].max").
Status CheckCloudReferences(const v1::Scene& in);
/// The SHA-256 of no bytes, 32 raw bytes: names the empty cloud, which is never by reference.
const std::string& EmptyCloudDigest();
/// The obstacle cloud comes by reference: a digest (not the empty cloud's) without the bytes,
/// or a delta.
bool ObstaclesByReference(const v1::Scene& in);
/// The feature cloud comes by reference: its digest (not the empty cloud's) without the bytes.
bool FeaturesByReference(const v1::Scene& in);

/// The plan request, translated and validated once (ValidatedPlanRequest::Check, errors named as
/// the proto names the fields; then the limits): the one place a PlanRequest is checked, so
/// Planner::Plan takes it as it is. `time_budget` is the effective budget (request or default,
/// capped at the limit; a request outside PlannerOptions' range is refused, not capped).
StatusOr<ValidatedPlanRequest> FromProto(const v1::PlanRequest& in, const Limits& limits,
                                         const ResolvedClouds& clouds = {});

struct ExtractCall {
  PointCloud features;
  std::vector<StoredObjective> memory;
  ObjectiveMemoryOptions memory_options;
  ExtractionOptions extraction;
};
StatusOr<ExtractCall> FromProto(const v1::ExtractObjectivesRequest& in, const Limits& limits);

struct EvaluateCall {
  RobotModel robot;
  Scene scene;
  Trajectory trajectory;
  std::vector<ObjectivePoints> objectives;  ///< memory's, then the request's list, with points
  EvaluatorOptions options;
};
StatusOr<EvaluateCall> FromProto(const v1::EvaluateTrajectoryRequest& in, const Limits& limits,
                                 const ResolvedClouds& clouds = {});

/// Points over all clouds of a request (for the limit, metrics and logs).
std::size_t RequestPoints(const v1::PlanRequest& in);
std::size_t RequestPoints(const v1::ExtractObjectivesRequest& in);
std::size_t RequestPoints(const v1::EvaluateTrajectoryRequest& in);

/// The outcome as the service names it (metric labels, logs, the worker's reply): upper snake
/// case, the PlanResponse.Outcome name for every outcome that is an answer ("CONVERGED"), the
/// same spelling for those that become errors ("START_IN_COLLISION").
std::string OutcomeName(PlanOutcome outcome);
/// A safe or no-safe plan result as a response (outcomes that are errors never get here).
void ToProto(const PlanResult& result, double time_budget, v1::PlanResponse* out);
void ToProto(const ExtractionResult& result, const std::vector<StoredObjective>& memory,
             double seconds, v1::ExtractObjectivesResponse* out);
void ToProto(const TrajectoryMetrics& metrics, v1::TrajectoryMetrics* out);
/// Each objective's representative points (proto ObjectivePointSet), in order.
void PointSetsToProto(const std::vector<ObjectivePoints>& objectives,
                      google::protobuf::RepeatedPtrField<v1::ObjectivePointSet>* out);
void ToProto(const MapReport& report, v1::MapReport* out);
void ToProto(const UnknownSpaceReport& report, v1::UnknownSpace* out);
/// A scene as sent: primitives, the obstacle cloud with its voxel size, the feature cloud (always
/// present, so that it is used as is).
void ToProto(const Scene& scene, v1::Scene* out);
/// A plan request from `start` to `goal` in `scene`, every other field at its default.
v1::PlanRequest ToPlanRequest(const Pose& start, const Eigen::Vector3d& goal, const Scene& scene);
/// The same for anything with `start`, `goal` and `scene` members (a scenes' BuiltinScene).
template <class Problem>
v1::PlanRequest ToPlanRequest(const Problem& p) {
  return ToPlanRequest(p.start, p.goal, p.scene);
}
/// Every field set, cameras included (the preset's name, "" for a custom robot).
void ToProto(const RobotModel& robot, v1::Robot* out);

// Small pieces, exposed for the tests and the client.
v1::Vector3 ToProto(const Eigen::Vector3d& v);
v1::Pose ToProto(const Pose& p);
Eigen::Vector3d FromProto(const v1::Vector3& v);
/// Quaternion all zero: identity. Otherwise must have unit norm within 1e-6.
Status FromProto(const std::string& field, const v1::Pose& in, Pose* out);

}  // namespace aquavis::convert

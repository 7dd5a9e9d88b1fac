#include "aquavis/load/scenarios.h"

#include <cmath>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/warm_starts.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/scenes/hard_scenes.h"
#include "aquavis/sim/closed_loop.h"
#include "aquavis/sim/feature_map.h"
#include "aquavis/sim/lidar.h"
#include "aquavis/sim/worlds.h"
#include "aquavis/v1/planner_service.pb.h"

namespace aquavis::load {
namespace {

constexpr double kReplanX = 4.0;  // metres along the path where the vehicle replans
constexpr std::size_t kMapPoints = 400000;

struct Replan {
  PointCloud frame;                       // every surface the lidar returns from the replan pose
  std::vector<Eigen::Vector3f> features;  // the feature map of the scans up to that pose
  v1::PlanRequest request;
};

// The feature map of the scans from x = 0 to `to` every 0.2 m (a 0.4 m/s vehicle scanning every
// 0.5 s), in `voxel` cells.
std::vector<Eigen::Vector3f> SensedFeatures(const sim::SimWorld& world, double to, double voxel) {
  const sim::Lidar lidar;
  sim::FeatureMap map(voxel, 60000);
  const int scans = int(std::lround(to / 0.2));
  for (int k = 0; k <= scans; ++k) {
    const Eigen::Vector3d at(0.2 * k, 0, 0);
    map.Add(lidar.Scan(world.sim, Pose(at, Eigen::Quaterniond::Identity())));
  }
  return map.Points();
}

Replan MakeReplan() {
  const sim::SimWorld world = sim::ShipwreckWorld();
  const sim::Lidar lidar;
  Replan r;
  const Pose here(Eigen::Vector3d(kReplanX, 0, 0), Eigen::Quaterniond::Identity());
  r.frame = lidar.ScanSurfaces(world.sim, here);
  r.features = SensedFeatures(world, kReplanX, 0.05);
  sim::ClosedLoopOptions o;
  r.request = sim::BaseRequest(world, o);
  v1::Scene* scene = r.request.mutable_scene();
  scene->clear_obstacles();  // what is sensed, not a prior map
  scene->mutable_obstacle_cloud()->set_xyz(convert::EncodeCloud(r.frame));
  scene->mutable_feature_cloud()->set_xyz(convert::EncodeCloud(PointCloud(r.features)));
  *r.request.mutable_start() = convert::ToProto(here);
  return r;
}

Workload Finish(std::string name, std::string description, Method m,
                const google::protobuf::Message& msg, std::size_t points) {
  Workload w;
  w.name = std::move(name);
  w.description = std::move(description);
  w.method = m;
  w.points = points;
  msg.SerializeToString(&w.request);
  return w;
}

Workload ReplanWorkload(const std::string& name) {
  const Replan r = MakeReplan();
  return Finish(name,
                "Plan from 4 m along the Shipwreck: a lidar frame of " +
                    std::to_string(r.frame.size()) + " returns as obstacles, a feature map of " +
                    std::to_string(r.features.size()) + " points",
                Method::kPlan, r.request, r.frame.size() + r.features.size());
}

// The wreck's solids every 4 cm, the floor under the route every 2 cm, to exactly kMapPoints.
PointCloud MapCloud(const BuiltinScene& wreck) {
  PointCloud cloud;
  for (const Obstacle& o : wreck.scene.obstacles) {
    const PointCloud s = SampleSurface(o, 0.04);
    cloud.insert(cloud.end(), s.begin(), s.end());
  }
  for (int i = 0; cloud.size() < kMapPoints; ++i) {
    const int per_row = 700;  // 14 m of floor at 2 cm, x in [-1, 13)
    const int column = i % per_row, row = i / per_row;
    cloud.emplace_back(-1.0f + 0.02f * float(column), -3.0f + 0.02f * float(row), -1.8f);
  }
  cloud.resize(kMapPoints);
  return cloud;
}

Workload MapWorkload() {
  const BuiltinScene wreck = ShipwreckScene();
  v1::PlanRequest req = convert::ToPlanRequest(wreck);
  req.mutable_robot()->set_preset("aqua2");
  v1::Scene* scene = req.mutable_scene();
  scene->clear_obstacles();
  const PointCloud cloud = MapCloud(wreck);
  scene->mutable_obstacle_cloud()->set_xyz(convert::EncodeCloud(cloud));
  return Finish("map400k",
                "Plan along the Shipwreck over a " + std::to_string(cloud.size()) +
                    "-point obstacle map, " + std::to_string(wreck.scene.feature_cloud.size()) +
                    " feature points",
                Method::kPlan, req, cloud.size() + wreck.scene.feature_cloud.size());
}

Workload ExtractWorkload() {
  const sim::SimWorld world = sim::ShipwreckWorld();
  const std::vector<Eigen::Vector3f> features = SensedFeatures(world, 12.0, 0.01);
  v1::ExtractObjectivesRequest req;
  req.mutable_features()->set_xyz(convert::EncodeCloud(PointCloud(features)));
  *req.mutable_extraction() = MakeReplan().request.extraction();
  return Finish("extract",
                "ExtractObjectives on the feature map of a whole pass along the Shipwreck (" +
                    std::to_string(features.size()) + " points, 1 cm voxels)",
                Method::kExtractObjectives, req, features.size());
}

Workload EvaluateWorkload() {
  const sim::SimWorld world = sim::ShipwreckWorld();
  v1::EvaluateTrajectoryRequest req;
  req.mutable_robot()->set_preset("aqua2");
  const BuiltinScene prior = ShipwreckScene();  // the pass of the built-in scene, its prior map
  *req.mutable_scene() = convert::ToPlanRequest(prior).scene();
  for (const Pose& p : StraightLine(prior.start, prior.goal, 30)) {
    *req.add_trajectory() = convert::ToProto(p);
  }
  for (const Eigen::Vector3d& c : world.feature_centres)
    *req.add_objectives() = convert::ToProto(c);
  return Finish("evaluate",
                "EvaluateTrajectory: a 30-state straight line past the Shipwreck, " +
                    std::to_string(world.feature_centres.size()) + " objectives",
                Method::kEvaluateTrajectory, req, prior.scene.obstacle_cloud.size());
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ScenarioNames() {
  return {{"replan", "the closed loop's replanning call: a lidar frame and a feature map"},
          {"map400k", "a plan over a 400,000-point obstacle map"},
          {"extract", "objective extraction only, on the feature map of a whole pass"},
          {"evaluate", "trajectory evaluation only"},
          {"overload", "the replan call at twice the calibrated capacity (open loop)"}};
}

StatusOr<Workload> MakeScenario(const std::string& field, const std::string& name) {
  if (name == "replan") return ReplanWorkload("replan");
  if (name == "map400k") return MapWorkload();
  if (name == "extract") return ExtractWorkload();
  if (name == "evaluate") return EvaluateWorkload();
  if (name == "overload") {
    Workload w = ReplanWorkload("overload");
    w.default_load = 2.0;
    w.description += "; open loop at 2 x the calibrated capacity unless told otherwise";
    return w;
  }
  std::string names;
  for (const auto& [n, d] : ScenarioNames()) names += (names.empty() ? "" : ", ") + n;
  return Status::InvalidArgument(field, "unknown scenario '" + name + "' (one of " + names + ")");
}

}  // namespace aquavis::load

#include "aquavis/planner/visibility.h"

#include <limits>

namespace aquavis {

double SightTolerance(const CollisionWorld& world, const VisibilityOptions& options) {
  return options.tolerance >= 0 ? options.tolerance : world.sight_tolerance();
}

bool SeesPoint(const CollisionWorld& world, const Camera& camera,
               const Eigen::Isometry3d& world_cam, const Eigen::Vector3d& p,
               const VisibilityOptions& options) {
  if (!camera.SeesPointInCameraFrame(world_cam.inverse() * p)) return false;
  if (!options.check_occlusion) return true;
  return world.SightLineFree(world_cam.translation(), p, SightTolerance(world, options));
}

namespace {

// Counts the points some camera sees, stopping once `enough` are.
int CountSeen(const CollisionWorld& world, const RobotModel& robot, const Pose& state,
              const ObjectivePoints& objective, const VisibilityOptions& options, int enough) {
  const Eigen::Isometry3d world_body = state.ToIsometry();
  std::vector<Eigen::Isometry3d> cams;
  cams.reserve(robot.cameras.size());
  for (const Camera& c : robot.cameras) cams.push_back(world_body * c.extrinsic);
  const auto seen = [&](const Eigen::Vector3d& p) {
    for (std::size_t c = 0; c < cams.size(); ++c) {
      if (SeesPoint(world, robot.cameras[c], cams[c], p, options)) return true;
    }
    return false;
  };
  if (objective.points.empty()) return seen(objective.centre) ? 1 : 0;
  int n = 0;
  for (const Eigen::Vector3d& p : objective.points) {
    n += seen(p) ? 1 : 0;
    if (n >= enough) break;
  }
  return n;
}

}  // namespace

int PointsSeen(const CollisionWorld& world, const RobotModel& robot, const Pose& state,
               const ObjectivePoints& objective, const VisibilityOptions& options) {
  return CountSeen(world, robot, state, objective, options, std::numeric_limits<int>::max());
}

bool Sees(const CollisionWorld& world, const RobotModel& robot, const Pose& state,
          const ObjectivePoints& objective, const VisibilityOptions& options) {
  return CountSeen(world, robot, state, objective, options, 1) > 0;
}

}  // namespace aquavis

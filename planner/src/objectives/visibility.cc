#include "aquavis/planner/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aquavis {

double SightTolerance(const CollisionWorld& world, const VisibilityOptions& options) {
  return options.tolerance >= 0 ? options.tolerance : world.sight_tolerance();
}

double SightEnd(const Eigen::Vector3d& eye, const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
                double tolerance) {
  const Eigen::Vector3d ray = eye - p;
  const double len = ray.norm();
  if (normal.isZero(0) || len == 0) return tolerance;
  // theta is the line's angle to p's tangent plane, sin(theta) = |ray . n| / |ray|: the line
  // leaves the slab of thickness `tolerance` over the plane after tolerance / sin(theta) metres.
  // The slab is the voxel's diagonal thick, not its width along n, because a noisy surface's
  // voxels stand farther out than one voxel: side by side on 20 scenes' dense, noisy and holed
  // maps, the diagonal's M came closer to a caster's against the true surfaces
  // (docs/benchmarks.md, "Visibility with normals").
  const double sine = std::abs(ray.dot(normal)) / len;
  return tolerance / std::max(sine, kMinSightSine);
}

bool SightFree(const CollisionWorld& world, const Eigen::Vector3d& eye, const Eigen::Vector3d& p,
               const Eigen::Vector3d& normal, double tolerance) {
  return world.SightLineFree(eye, p, SightEnd(eye, p, normal, tolerance));
}

bool SeesPoint(const CollisionWorld& world, const Camera& camera,
               const Eigen::Isometry3d& world_cam, const Eigen::Vector3d& p,
               const Eigen::Vector3d& normal, const VisibilityOptions& options) {
  if (!camera.SeesPointInCameraFrame(world_cam.inverse() * p)) return false;
  if (!options.check_occlusion) return true;
  return SightFree(world, world_cam.translation(), p, normal, SightTolerance(world, options));
}

bool SeesPoint(const CollisionWorld& world, const Camera& camera,
               const Eigen::Isometry3d& world_cam, const Eigen::Vector3d& p,
               const VisibilityOptions& options) {
  return SeesPoint(world, camera, world_cam, p, Eigen::Vector3d::Zero(), options);
}

namespace {

// Counts the points some camera sees, stopping once `enough` are.
int CountSeen(const CollisionWorld& world, const RobotModel& robot, const Pose& state,
              const ObjectivePoints& objective, const VisibilityOptions& options, int enough) {
  const Eigen::Isometry3d world_body = state.ToIsometry();
  std::vector<Eigen::Isometry3d> cams;
  cams.reserve(robot.cameras.size());
  for (const Camera& c : robot.cameras) cams.push_back(world_body * c.extrinsic);
  const auto seen = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
    for (std::size_t c = 0; c < cams.size(); ++c) {
      if (SeesPoint(world, robot.cameras[c], cams[c], p, normal, options)) return true;
    }
    return false;
  };
  if (objective.points.empty()) return seen(objective.centre, Eigen::Vector3d::Zero()) ? 1 : 0;
  int n = 0;
  for (std::size_t k = 0; k < objective.points.size(); ++k) {
    n += seen(objective.points[k], objective.NormalAt(k)) ? 1 : 0;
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

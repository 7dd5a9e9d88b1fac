// AquaNav's sampling-based warm start: RRT-Connect (Kuffner and LaValle, 2000) in position space,
// with edges checked as the swept hull of the real body facing along the edge (how the waypoint
// follower flies it) at the requested clearance, then shortcut smoothing. Deterministic for a seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/stop_condition.h"

namespace aquavis {

struct RrtOptions {
  double step = 0.6;        ///< longest tree edge, metres
  int max_samples = 20000;  ///< samples before giving up
  /// Metres. The first half of the samples fall in the box of start, goal and the primitives'
  /// centres grown by this; the rest alternate between it and the box that also holds every
  /// obstacle's extent (cloud boxes included), grown by this.
  double bounds_margin = 3.0;
  int shortcut_attempts = 60;  ///< random shortcut tries after a path is found
};

/// A collision-free polyline from start to goal, or nullopt (no path within the sample budget or
/// before `stop`). `body_size` and `clearance` as in RobotModel.
std::optional<std::vector<Eigen::Vector3d>> RrtConnect(
    const CollisionWorld& world, const Eigen::Vector3d& body_size, double clearance,
    const Eigen::Vector3d& start, const Eigen::Vector3d& goal, const RrtOptions& options,
    std::uint64_t seed, const StopCondition& stop = {});

}  // namespace aquavis

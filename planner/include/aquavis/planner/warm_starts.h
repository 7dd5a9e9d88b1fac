// Initial trajectories for the optimizer (the planner's warm starts): the straight line, AquaNav's
// sampling-based path (RRT-Connect, resampled), and sin-shaped detours to the four sides.
//
// Every warm start has n states, the first equal to the start pose and the last at the goal
// position; the states face along the path (FacingAlong), with zero roll.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "aquavis/planner/pose.h"

namespace aquavis {

struct WarmStart {
  std::string name;  ///< "straight", "rrt_connect", "detour_left", "detour_right", "detour_up", ...
  Trajectory trajectory;
};

/// n states at equal arc length along the polyline `path` (>= 2 points); each faces the next state,
/// the first is `start` (its position should be path.front()).
Trajectory ResamplePath(const std::vector<Eigen::Vector3d>& path, const Pose& start, int n);

/// Straight line of `n` states from start to goal, every state facing the goal with zero roll.
Trajectory StraightLine(const Pose& start, const Eigen::Vector3d& goal, int n);

/// StraightLine from start to goal, states facing the goal, with the first
/// state replaced by `start` (its own orientation).
Trajectory StraightWarmStart(const Pose& start, const Eigen::Vector3d& goal, int n);

/// Detours bulging by `amplitude` metres (sin-shaped, largest halfway) to the left, right, up and
/// down of the straight line, in that order. "Left" is world z cross the travel direction (world y
/// for vertical travel), "up" completes the frame.
std::vector<WarmStart> DetourWarmStarts(const Pose& start, const Eigen::Vector3d& goal,
                                        double amplitude, int n);

}  // namespace aquavis

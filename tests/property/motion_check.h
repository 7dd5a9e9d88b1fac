// The independent safety check of a trajectory (safety_property.cc, the randomized traffic test):
// the scene's exact obstacles as convex pieces, and the follower's continuous motion sampled
// densely against them with convex_distance.h's GJK.
#pragma once

#include <vector>

#include "aquavis/planner/pose.h"
#include "aquavis/planner/scene.h"
#include "convex_distance.h"

namespace aquavis::property {

/// The primitives, every mesh triangle, and the occupied voxels recomputed from the obstacle
/// cloud (voxel (i, j, k) is [i v, (i+1) v) x ...; the scene's contract), as convex pieces.
std::vector<Convex> Pieces(const Scene& scene);

struct MotionCheck {
  double min_clearance = 0;  ///< smallest upper bound seen over samples and pieces (inf: none)
  long samples = 0;
  bool violated = false;  ///< some sample's distance (upper bound) is below `required`
  Pose worst_pose;        ///< the sample with the smallest distance
  std::size_t worst_piece = 0;
  std::size_t worst_segment = 0;
};

/// Samples the motion between consecutive states (position linear, orientation slerp) so that no
/// point of the body box (full extents `body`) moves more than `step` metres between samples.
MotionCheck CheckMotion(const std::vector<Pose>& trajectory, const Eigen::Vector3d& body,
                        double required, const std::vector<Convex>& pieces, double step);

}  // namespace aquavis::property

// The query volumes of the collision world's distance queries and the maths of their witnesses
// (internal). A body query is the robot's box at one pose; a swept query is the convex hull of the
// box at two poses a and b (the 16 corners), the volume the body sweeps between two states when
// it moves along the straight segment and slerp between them, bounded by the hull for a box
// (docs/architecture.md, "Clearance along the motion").
//
// The gradient of a swept distance needs to know how the witness point on the hull moves with
// each pose: SplitSweptWitness writes the witness as alpha * witness_a + (1 - alpha) * witness_b
// with witness_a on the box at a and witness_b on the box at b. GapAlong is the certificate that
// makes a separated distance safe: a lower bound on the true distance along any direction.
#pragma once

#include <fcl/narrowphase/collision_object.h>

#include <memory>

#include <Eigen/Core>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/obstacle.h"
#include "aquavis/planner/pose.h"

namespace aquavis::internal {

/// A query volume: the FCL object plus what is needed to split witness gradients.
struct QueryVolume {
  std::unique_ptr<fcl::CollisionObjectd> object;
  bool swept = false;
  Eigen::Vector3d body_size;
  Pose a, b;  ///< a == b for a body query
};

/// The robot's box of full extents `size` (metres, body frame) at `pose`.
QueryVolume BodyVolume(const Eigen::Vector3d& size, const Pose& pose);

/// The hull of the box at poses a and b (16 corners, world frame).
QueryVolume SweptVolume(const Eigen::Vector3d& size, const Pose& a, const Pose& b);

/// Fills d's alpha, witness_a and witness_b from its point_on_robot and normal (see the file
/// comment). `exact`: decompose the witness over the hull's vertices on the supporting plane;
/// otherwise (and when no decomposition fits, or the pair overlaps) the deeper body's support
/// point owns the gradient, blended near a tie.
void SplitSweptWitness(const QueryVolume& q, bool exact, ObstacleDistance* d);

/// The gap between the query volume and the obstacle along the unit direction `n` (obstacle
/// towards robot): min over the volume of n.x minus max over the obstacle of n.y. A lower bound
/// on the distance for any n, equal to it along the true witness direction. A mesh comes as a
/// single-triangle piece.
double GapAlong(const QueryVolume& q, const Obstacle& o, const Eigen::Vector3d& n);

}  // namespace aquavis::internal

// Clearance of the continuous motion a waypoint follower executes between two states: position
// linear, orientation slerp (constant angular rate about one axis), both over t in [0, 1].
//
// The swept hull L of Eq. HH_s (the convex hull of the body at the two end poses) contains the
// body at every t only when the orientation does not change. With rotation angle theta, a body
// point b (body frame, origin at the box centre) moves on an arc about the rotation axis; its
// distance from the chord between its two end positions, at the same t, is at most
//   r (1 - cos(theta / 2)),   r = |b| projected off the axis,
// (the arc's sagitta, reached at t = 1/2; the translation is linear in t on both sides and
// cancels). The chord point at t is in L, so the body at t lies within
//   delta(theta) = r_max (1 - cos(theta / 2))
// of L, r_max the largest distance of a body corner from the axis, and the motion's clearance is
// at least sd(L) - delta. MotionClearance subdivides the segment into m equal slerp pieces, m the
// smallest with delta(theta / m) <= `tolerance`, and returns min_j sd(L_j) - delta_j: a lower
// bound on the clearance of the whole motion, and equal to sd(L) for pure translations.
#pragma once

#include <Eigen/Core>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/pose.h"

namespace aquavis {

/// Default subdivision tolerance of MotionClearance: each piece's hull is off the motion by at most
/// this many metres (the bound above), so the bound is within ~1 mm of the exact clearance.
inline constexpr double kDefaultMotionTolerance = 1e-3;

/// The pose at parameter t in [0, 1] of the follower's motion from a to b.
Pose InterpolateMotion(const Pose& a, const Pose& b, double t);

/// Rotation angle of a^-1 b, radians in [0, pi].
double RotationAngle(const Pose& a, const Pose& b);

/// delta(theta) above for a box of full extents `body_size` rotating from a to b (metres).
double RotationSweepBound(const Eigen::Vector3d& body_size, const Pose& a, const Pose& b);

/// Lower bound on the signed clearance of the body moving from a to b (see above). Only obstacles
/// within `reach` metres matter: returns +infinity when none is within reach of any piece.
double MotionClearance(const CollisionWorld& world, const Eigen::Vector3d& body_size, const Pose& a,
                       const Pose& b, double reach, double tolerance = kDefaultMotionTolerance);

}  // namespace aquavis

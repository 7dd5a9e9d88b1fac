// Poses and trajectories.
//
// Frames (documented once here and in the README):
//   world:  right-handed, z up. Units: metres, radians, seconds throughout.
//   body:   x forward, y left, z up; origin at the centre of the body box.
//   camera: optical axis = camera x axis (the paper projects [d_vis 0 0 1]^T in the camera frame),
//           y left, z up, so an untilted camera looks along body x. Horizontal field of view is
//           measured in the camera x-y plane, vertical in the camera x-z plane.
// A Pose is the transform body -> world (the paper's T_w^s): p_world = R * p_body + t.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace aquavis {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< metres, world frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< body -> world, unit norm

  Pose() = default;
  Pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) : position(p), orientation(q) {}

  /// Intrinsic Z-Y-X (yaw, then pitch, then roll) angles in radians: R = Rz(yaw) Ry(pitch)
  /// Rx(roll). Positive pitch points the nose down (right-hand rule about body y, which points
  /// left).
  static Pose FromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);

  Eigen::Isometry3d ToIsometry() const;
  static Pose FromIsometry(const Eigen::Isometry3d& iso);

  /// Maps a point from the body frame to the world frame.
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& p_body) const {
    return orientation * p_body + position;
  }
  /// Roll angle (rotation about body x) in the Z-Y-X convention above.
  double Roll() const;
};

/// Orientation whose body x axis points along `direction` (non-zero), rolled by `roll` about it:
/// R = Rz(yaw) Ry(pitch) Rx(roll), the way the waypoint follower faces its next waypoint.
Eigen::Quaterniond FacingAlong(const Eigen::Vector3d& direction, double roll = 0.0);

/// A trajectory is the sequence of states s_1..s_n of the paper.
using Trajectory = std::vector<Pose>;

}  // namespace aquavis

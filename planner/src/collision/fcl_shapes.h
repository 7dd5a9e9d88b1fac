// The collision world's FCL shapes (internal): an obstacle as an FCL geometry, poses as FCL
// transforms, and the box corner and support maps the swept-hull maths and the certificates use.
// Frames: Obstacle::pose maps the shape's frame to the world; Pose::ToWorld maps the robot body's.
#pragma once

#include <fcl/math/geometry.h>
#include <fcl/narrowphase/collision_object.h>

#include <array>
#include <memory>

#include <Eigen/Geometry>

#include "aquavis/planner/obstacle.h"
#include "aquavis/planner/pose.h"

namespace aquavis::internal {

using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

fcl::Transform3d ToFcl(const Eigen::Isometry3d& iso);

/// The obstacle's shape as an FCL geometry in its own frame: boxes and voxels as fcl::Box,
/// spheres, cylinders, and a mesh as a BVH model (the world itself splits meshes into
/// single-triangle convex pieces; see BuildObjects).
GeometryPtr MakeGeometry(const Obstacle& o);

/// The eight corners of a centred box of full extents `size` (body frame). Inline: the
/// certificates call it for every narrowphase pair.
inline std::array<Eigen::Vector3d, 8> BoxCorners(const Eigen::Vector3d& size) {
  std::array<Eigen::Vector3d, 8> c;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    c[i] = Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                           (i & 4) ? h.z() : -h.z());
  }
  return c;
}

/// Support point (farthest corner along `dir`) of the box of extents `size` at `pose`, world frame.
inline Eigen::Vector3d BoxSupport(const Eigen::Vector3d& size, const Pose& pose,
                                  const Eigen::Vector3d& dir) {
  const Eigen::Vector3d d_body = pose.orientation.conjugate() * dir;
  const Eigen::Vector3d h = 0.5 * size;
  const Eigen::Vector3d corner(d_body.x() >= 0 ? h.x() : -h.x(), d_body.y() >= 0 ? h.y() : -h.y(),
                               d_body.z() >= 0 ? h.z() : -h.z());
  return pose.ToWorld(corner);
}

}  // namespace aquavis::internal

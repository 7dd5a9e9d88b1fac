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

/// The eight corners of a centred box of full extents `size` (body frame).
std::array<Eigen::Vector3d, 8> BoxCorners(const Eigen::Vector3d& size);

/// Support point (farthest corner along `dir`) of the box of extents `size` at `pose`, world frame.
Eigen::Vector3d BoxSupport(const Eigen::Vector3d& size, const Pose& pose,
                           const Eigen::Vector3d& dir);

}  // namespace aquavis::internal

// An independent ray caster: what a camera sees, written apart from the planner's visibility.h
// (its own entry tests for boxes, spheres, cylinders and voxels, its own frustum arithmetic), so
// that the conformance test (tests/planner/visibility_test.cc) and the occluder harness
// (occluder_scenes.cc) judge the library against something that does not share its code.
//
// A camera at pose `cam` (camera -> world; x forward, y left, z up in the camera frame) sees p
// when p lies in front of it with |atan2(y, x)| <= hfov / 2, |atan2(z, x)| <= vfov / 2 and
// min_range <= |p| <= max_range (camera frame), and the segment from the camera centre to p enters
// no primitive and no occupied voxel short of p's untested end: `tol` metres of the line, or,
// when p has a surface normal n, the part of the line less than `tol` above p's tangent plane
// (the line's angle to the plane taken as at least 15 degrees).
#pragma once

#include <array>
#include <set>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aquavis/planner/pose.h"
#include "aquavis/planner/scene.h"

namespace aquavis::property {

/// Occupied voxels by index: voxel (i, j, k) is [i v, (i+1) v) x [j v, (j+1) v) x [k v, (k+1) v).
using VoxelSet = std::set<std::array<long, 3>>;

/// A camera's frustum; the defaults are Camera's (robot_model.h): 120 x 90 degrees, 0 to 6 m.
struct CasterFrustum {
  double hfov = 2.0943951023931953;
  double vfov = 1.5707963267948966;
  double min_range = 0;
  double max_range = 6;
};

/// A camera on the body: body -> camera, and its frustum.
struct CasterCamera {
  Eigen::Isometry3d extrinsic = Eigen::Isometry3d::Identity();
  CasterFrustum frustum;
};

/// The occupied voxels of `cloud` at `voxel` metres.
VoxelSet Voxelize(const PointCloud& cloud, double voxel);

/// The segment from `eye` to `p`, less its untested end (above; `normal` zero: none), enters
/// none of `prims` (boxes, spheres, cylinders; any other shape aborts) and none of `voxels`.
bool CasterSightFree(const std::vector<Obstacle>& prims, const VoxelSet& voxels, double voxel,
                     const Eigen::Vector3d& eye, const Eigen::Vector3d& p, double tol,
                     const Eigen::Vector3d& normal = Eigen::Vector3d::Zero());

/// In the frustum and CasterSightFree.
bool CasterSees(const std::vector<Obstacle>& prims, const VoxelSet& voxels, double voxel,
                const Eigen::Isometry3d& cam, const Eigen::Vector3d& p, double tol,
                const CasterFrustum& frustum = {},
                const Eigen::Vector3d& normal = Eigen::Vector3d::Zero());

/// M (the paper's Eq. eq_M_exec (1)): the fraction of `states` at which some camera sees some point
/// of some objective (each objective a list of world points), against `prims` alone.
double CasterM(const std::vector<Obstacle>& prims, const std::vector<CasterCamera>& cameras,
               const std::vector<Pose>& states,
               const std::vector<std::vector<Eigen::Vector3d>>& objectives, double tol);

}  // namespace aquavis::property

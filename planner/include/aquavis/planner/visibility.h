// What "a camera sees an objective" means: one definition, used by the evaluator (M, Eq.
// eq_M_exec), the planner's answers, the closed loop and the experiments.
//
// An objective is a set of representative points of the surface it was extracted from (its
// cluster's points, ObjectiveExtractor; a user objective or an old client's stored one: its centre
// alone). Camera c on the body at pose s sees objective v when at least one point p of v
//   1. lies in c's frustum: |azimuth| <= hfov/2, |elevation| <= vfov/2, min_range <= range <=
//      max_range (Camera::SeesPointInCameraFrame), and
//   2. with occlusion checked, the segment from c's centre to p touches no obstacle except near p
//      (CollisionWorld::SightLineFree): within its last `tolerance` metres when p has no normal;
//      when it has one (ObjectivePoints::normals), within `tolerance` of p's tangent plane: the
//      line's last tolerance / max(sin(theta), kMinSightSine) metres, theta the line's angle to
//      the plane (SightEnd). The obstacle cloud's boxes count as their voxels occupy space, without
//      the map stage's margins.
// The tolerance comes from the scene's own geometry (CollisionWorld::sight_tolerance): against
// the obstacle cloud's voxels their diagonal, sqrt(3) voxel_size (a mapped point lies anywhere in
// its voxel); against primitives and meshes 1 mm (points on their surfaces). With a normal, what
// is left untested is a slab of that thickness over the point's own surface, whatever the
// angle: the voxels of the surface a point lies on, which stand up to a voxel or more (noise)
// in front of the true surface, do not hide it from oblique cameras, and an occluder farther
// from the surface than tolerance + voxel_size (a plate 0.3 m in front of a patch in a 0.1 m
// cloud) hides it from every angle. A point on a solid's
// surface is therefore seen from the side it faces and hidden from behind, where the sight line
// crosses the solid; a cloud's surface thinner than the tolerance hides nothing behind it within
// the tolerance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/objective_points.h"
#include "aquavis/planner/pose.h"
#include "aquavis/planner/robot_model.h"

namespace aquavis {

struct VisibilityOptions {
  bool check_occlusion = true;  ///< the sight line must be free (default on)
  /// Metres of the sight line at the point left untested; negative (default): the world's
  /// CollisionWorld::sight_tolerance().
  double tolerance = -1;
};

/// The tolerance `options` asks for: its own, or the world's sight_tolerance() when negative.
double SightTolerance(const CollisionWorld& world, const VisibilityOptions& options);

/// sin(15 degrees): sight lines closer to the point's tangent plane leave untested what one at
/// 15 degrees would, at most 1 / sin(15 deg) = 3.86 tolerances of the line.
constexpr double kMinSightSine = 0.25881904510252074;

/// Metres of the sight line from `eye` to `p` left untested (the definition above): `tolerance`
/// when `normal` is zero, else tolerance / max(|sin(theta)|, kMinSightSine).
double SightEnd(const Eigen::Vector3d& eye, const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
                double tolerance);

/// world.SightLineFree(eye, p, SightEnd(eye, p, normal, tolerance)).
bool SightFree(const CollisionWorld& world, const Eigen::Vector3d& eye, const Eigen::Vector3d& p,
               const Eigen::Vector3d& normal, double tolerance);

/// True when the camera at `world_cam` (camera -> world) sees `p` (the definition above).
bool SeesPoint(const CollisionWorld& world, const Camera& camera,
               const Eigen::Isometry3d& world_cam, const Eigen::Vector3d& p,
               const VisibilityOptions& options = {});
/// The same for a point with a surface normal (unit, or zero: none).
bool SeesPoint(const CollisionWorld& world, const Camera& camera,
               const Eigen::Isometry3d& world_cam, const Eigen::Vector3d& p,
               const Eigen::Vector3d& normal, const VisibilityOptions& options = {});

/// How many of `objective`'s points (its centre when it has none) some camera of `robot` at
/// `state` sees; 0 when none. A point counts once however many cameras see it.
int PointsSeen(const CollisionWorld& world, const RobotModel& robot, const Pose& state,
               const ObjectivePoints& objective, const VisibilityOptions& options = {});
/// PointsSeen(...) > 0, stopping at the first point seen.
bool Sees(const CollisionWorld& world, const RobotModel& robot, const Pose& state,
          const ObjectivePoints& objective, const VisibilityOptions& options = {});

}  // namespace aquavis

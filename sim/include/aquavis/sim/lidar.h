// The simulated lidar that stands in for the stereo-VIO features (paper, "Experimental Results"):
// the field of view of the Aqua2 front camera (120 x 90 degrees, tilted down 40 degrees), 100 x 75
// rays, range 6 m, returning 3D points (world frame) only where a ray first hits a feature-rich
// region of a surface.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "aquavis/planner/obstacle.h"
#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/pose.h"

namespace aquavis::sim {

/// A feature-rich region: hits on obstacle `obstacle` whose point, in that obstacle's frame, lies
/// in `box` return points.
struct FeatureRegion {
  std::size_t obstacle = 0;
  Eigen::AlignedBox3d box;
};

/// Obstacles (boxes, spheres, cylinders, triangle meshes, voxels) and their feature-rich regions.
struct SimScene {
  std::vector<Obstacle> obstacles;
  std::vector<FeatureRegion> features;
};

struct LidarOptions {
  int horizontal_rays = 100;         ///< across hfov
  int vertical_rays = 75;            ///< across vfov
  double hfov = 2.0943951023931953;  ///< radians (120 degrees)
  double vfov = 1.5707963267948966;  ///< radians (90 degrees)
  double range = 6.0;                ///< metres
  /// body -> sensor; the sensor looks along its +x. Default: the Aqua2 front camera, tilted down
  /// 40 degrees (as RobotModel::Aqua2()).
  Eigen::Isometry3d mount = [] {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() = Eigen::AngleAxisd(40.0 * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitY())
                     .toRotationMatrix();
    return m;
  }();
};

class Lidar {
 public:
  explicit Lidar(LidarOptions options = {});
  int rays() const { return static_cast<int>(directions_.size()); }
  /// Unit ray directions in the sensor frame, row by row.
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }
  /// One scan from the body pose: the first hit of every ray within range, kept when it lies in
  /// a feature region of the obstacle it hits.
  PointCloud Scan(const SimScene& scene, const Pose& body) const;
  /// One scan of every surface: the first hit of every ray within range, feature-rich or not
  /// (what a range sensor returns for the obstacle map). At most rays() points.
  PointCloud ScanSurfaces(const SimScene& scene, const Pose& body) const;
  /// Points in the water every `stride`-th ray (of rows and of columns) crossed before its first
  /// hit (or its range): one every `step` metres from step / 2 on, none within step / 2 of the
  /// hit. What the sensor saw to be free (Scene.observations.free_points); `step` > 0, stride >= 1.
  PointCloud ScanFree(const SimScene& scene, const Pose& body, double step, int stride) const;

 private:
  LidarOptions options_;
  std::vector<Eigen::Vector3d> directions_;
};

/// Distance along the ray (origin, unit dir) to obstacle `o`, or a negative number for a miss.
double RayHit(const Obstacle& o, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

}  // namespace aquavis::sim

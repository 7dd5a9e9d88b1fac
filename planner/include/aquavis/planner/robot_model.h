// The robot: a box-shaped body plus any number of cameras (frames in pose.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aquavis/status/status.h"

namespace aquavis {

/// A camera's extrinsics and visibility region F_s (paper Fig. 3): a pyramid frustum around the
/// camera x axis, |azimuth| <= hfov/2, |elevation| <= vfov/2, min_range <= |p| <= max_range.
struct Camera {
  std::string name = "camera";
  /// body -> camera transform (the paper's T_r^c); p_body = extrinsic * p_camera.
  Eigen::Isometry3d extrinsic = Eigen::Isometry3d::Identity();
  double hfov = 2.0943951023931953;  ///< horizontal field of view, radians, in (0, pi). 120 deg.
  double vfov = 1.5707963267948966;  ///< vertical field of view, radians, in (0, pi). 90 deg.
  double min_range = 0.0;            ///< metres, >= 0
  double max_range = 6.0;            ///< metres, > min_range

  /// True when the point (camera frame) lies inside the frustum.
  bool SeesPointInCameraFrame(const Eigen::Vector3d& p_camera) const;
};

struct RobotModel {
  std::string name = "custom";
  /// Full extents of the body box (x length, y width, z height), metres, all > 0.
  Eigen::Vector3d body_size{0.65, 0.45, 0.13};
  std::vector<Camera> cameras;
  double clearance = 0.6;  ///< d_safe: required distance body-to-obstacle, metres, >= 0
  double d_vis = 1.0;  ///< desired viewing distance of an objective (Eq. spec_vis (6)), metres, > 0
  double speed = 0.4;  ///< cruise speed of the waypoint follower, m/s, > 0

  /// Checks every field; the error names the field, e.g. "cameras[1].hfov: must be in (0, pi),
  /// got 4.2". `prefix` is prepended to field names ("robot." gives "robot.cameras[1].hfov").
  Status Validate(const std::string& prefix = "") const;

  /// The paper's Aqua2: 0.65 x 0.45 x 0.13 m body; one forward stereo camera, 120 x 90 deg,
  /// tilted down 40 deg, range 6 m; clearance 0.6 m, d_vis 1.0 m, speed 0.4 m/s.
  static RobotModel Aqua2();
  /// Aqua2 plus a downward-looking camera (optical axis along body -z, 90 x 70 deg, range 4 m),
  /// so that every multi-camera code path is exercised.
  static RobotModel Aqua2DualCamera();
};

/// Preset by name: "aqua2" or "aqua2_dual" (case-sensitive). nullopt for an unknown name.
std::optional<RobotModel> RobotPreset(std::string_view name);
/// Names accepted by RobotPreset.
std::vector<std::string> RobotPresetNames();

}  // namespace aquavis

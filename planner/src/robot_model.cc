#include "aquavis/planner/robot_model.h"

#include <cmath>

#include "aquavis/planner/field_checks.h"

namespace aquavis {
namespace {
constexpr double kPi = 3.14159265358979323846;
double Deg(double d) { return d * kPi / 180.0; }

// Camera whose optical (x) axis is the body x axis pitched down by `tilt_down` radians.
Eigen::Isometry3d Extrinsic(const Eigen::Vector3d& position, double tilt_down) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(tilt_down, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.translation() = position;
  return t;
}
}  // namespace

bool Camera::SeesPointInCameraFrame(const Eigen::Vector3d& p) const {
  const double range = p.norm();
  if (range < min_range || range > max_range || p.x() <= 0.0) return false;
  // Azimuth in the camera x-y plane, elevation in the x-z plane (pyramid frustum).
  return std::abs(std::atan2(p.y(), p.x())) <= 0.5 * hfov &&
         std::abs(std::atan2(p.z(), p.x())) <= 0.5 * vfov;
}

Status RobotModel::Validate(const std::string& prefix) const {
  using checks::CheckNonNegative;
  using checks::CheckOpen;
  using checks::CheckPositive;
  for (int k = 0; k < 3; ++k) {
    static const char* kAxis[3] = {"x", "y", "z"};
    AQUAVIS_RETURN_IF_ERROR(CheckPositive(prefix + "body_size." + kAxis[k], body_size[k]));
  }
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "clearance", clearance));
  AQUAVIS_RETURN_IF_ERROR(CheckPositive(prefix + "d_vis", d_vis));
  AQUAVIS_RETURN_IF_ERROR(CheckPositive(prefix + "speed", speed));
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Camera& c = cameras[i];
    const std::string f = prefix + "cameras[" + std::to_string(i) + "].";
    AQUAVIS_RETURN_IF_ERROR(checks::CheckRigid(f + "extrinsic", c.extrinsic));
    AQUAVIS_RETURN_IF_ERROR(CheckOpen(f + "hfov", c.hfov, 0.0, kPi, "(0, pi)"));
    AQUAVIS_RETURN_IF_ERROR(CheckOpen(f + "vfov", c.vfov, 0.0, kPi, "(0, pi)"));
    AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(f + "min_range", c.min_range));
    if (!(std::isfinite(c.max_range) && c.max_range > c.min_range)) {
      return Status::InvalidArgument(f + "max_range", "must be finite and > min_range (" +
                                                          checks::Num(c.min_range) + "), got " +
                                                          checks::Num(c.max_range));
    }
  }
  return Status::Ok();
}

RobotModel RobotModel::Aqua2() {
  RobotModel r;
  r.name = "aqua2";
  r.body_size = Eigen::Vector3d(0.65, 0.45, 0.13);
  Camera front;
  front.name = "front_stereo";
  front.extrinsic = Extrinsic(Eigen::Vector3d(0.30, 0.0, 0.0), Deg(40.0));
  front.hfov = Deg(120.0);
  front.vfov = Deg(90.0);
  front.min_range = 0.0;
  front.max_range = 6.0;
  r.cameras = {front};
  r.clearance = 0.6;
  r.d_vis = 1.0;
  r.speed = 0.4;
  return r;
}

RobotModel RobotModel::Aqua2DualCamera() {
  RobotModel r = Aqua2();
  r.name = "aqua2_dual";
  Camera down;
  down.name = "down";
  down.extrinsic = Extrinsic(Eigen::Vector3d(0.0, 0.0, -0.065), Deg(90.0));
  down.hfov = Deg(90.0);
  down.vfov = Deg(70.0);
  down.min_range = 0.0;
  down.max_range = 4.0;
  r.cameras.push_back(down);
  return r;
}

std::optional<RobotModel> RobotPreset(std::string_view name) {
  if (name == "aqua2") return RobotModel::Aqua2();
  if (name == "aqua2_dual") return RobotModel::Aqua2DualCamera();
  return std::nullopt;
}

std::vector<std::string> RobotPresetNames() { return {"aqua2", "aqua2_dual"}; }

}  // namespace aquavis

#include "aquavis/planner/pose.h"

#include <cmath>

namespace aquavis {

Pose Pose::FromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return Pose(Eigen::Vector3d(x, y, z), q.normalized());
}

Eigen::Isometry3d Pose::ToIsometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = orientation.normalized().toRotationMatrix();
  iso.translation() = position;
  return iso;
}

Pose Pose::FromIsometry(const Eigen::Isometry3d& iso) {
  return Pose(iso.translation(), Eigen::Quaterniond(iso.linear()).normalized());
}

Eigen::Quaterniond FacingAlong(const Eigen::Vector3d& d, double roll) {
  const double yaw = std::atan2(d.y(), d.x());
  const double pitch = -std::atan2(d.z(), std::hypot(d.x(), d.y()));
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .normalized();
}

double Pose::Roll() const {
  // R = Rz Ry Rx: roll = atan2(R(2,1), R(2,2)).
  const Eigen::Matrix3d r = orientation.normalized().toRotationMatrix();
  return std::atan2(r(2, 1), r(2, 2));
}

}  // namespace aquavis

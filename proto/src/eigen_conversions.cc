#include "aquavis/v1/eigen_conversions.h"

#include <cstring>

namespace aquavis::v1 {

static_assert(sizeof(float) == 4, "float32 expected");  // and a little-endian target

Vector3 ToProto(const Eigen::Vector3d& v) {
  Vector3 p;
  p.set_x(v.x());
  p.set_y(v.y());
  p.set_z(v.z());
  return p;
}

Eigen::Vector3d ToEigen(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

Quaternion ToProto(const Eigen::Quaterniond& q) {
  Quaternion p;
  p.set_w(q.w());
  p.set_x(q.x());
  p.set_y(q.y());
  p.set_z(q.z());
  return p;
}

Eigen::Quaterniond ToEigen(const Quaternion& q) {
  if (q.w() == 0 && q.x() == 0 && q.y() == 0 && q.z() == 0) return Eigen::Quaterniond::Identity();
  return {q.w(), q.x(), q.y(), q.z()};
}

Pose ToProto(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  Pose p;
  *p.mutable_position() = ToProto(position);
  *p.mutable_orientation() = ToProto(orientation);
  return p;
}

Eigen::Isometry3d ToIsometry(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = ToEigen(p.orientation()).normalized().toRotationMatrix();
  t.translation() = ToEigen(p.position());
  return t;
}

std::string PackCloud(const std::vector<Eigen::Vector3f>& points) {
  std::string bytes(12 * points.size(), '\0');
  for (std::size_t i = 0; i < points.size(); ++i) std::memcpy(&bytes[12 * i], points[i].data(), 12);
  return bytes;
}

bool UnpackCloud(const std::string& bytes, std::vector<Eigen::Vector3f>* points) {
  if (bytes.size() % 12 != 0) return false;
  points->resize(bytes.size() / 12);
  for (std::size_t i = 0; i < points->size(); ++i) {
    std::memcpy((*points)[i].data(), bytes.data() + 12 * i, 12);
  }
  return true;
}

}  // namespace aquavis::v1

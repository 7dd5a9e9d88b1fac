// Eigen <-> aquavis.v1 message helpers shared by the server and the client (no planner types):
// vectors, unit quaternions, poses and packed float32 xyz clouds (types.proto).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "aquavis/v1/types.pb.h"

namespace aquavis::v1 {

Vector3 ToProto(const Eigen::Vector3d& v);
Eigen::Vector3d ToEigen(const Vector3& v);
Quaternion ToProto(const Eigen::Quaterniond& q);
/// All-zero means identity (types.proto); otherwise as given (no renormalization).
Eigen::Quaterniond ToEigen(const Quaternion& q);
Pose ToProto(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
Eigen::Isometry3d ToIsometry(const Pose& p);

/// 12 bytes per point, little-endian float32 x, y, z.
std::string PackCloud(const std::vector<Eigen::Vector3f>& points);
/// False when the byte length is not a multiple of 12.
bool UnpackCloud(const std::string& bytes, std::vector<Eigen::Vector3f>* points);

}  // namespace aquavis::v1

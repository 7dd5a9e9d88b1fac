// Small helpers that format "<field>: <reason>, got <value>" errors consistently.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/status.h"

namespace aquavis::internal {

inline std::string Num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// OK when lo < v < hi (open interval), else "<field>: must be in (lo_text, hi_text), got v".
inline Status CheckOpen(const std::string& field, double v, double lo, double hi,
                        const std::string& range_text) {
  if (!(std::isfinite(v) && v > lo && v < hi)) {
    return Status::InvalidArgument(field, "must be in " + range_text + ", got " + Num(v));
  }
  return Status::Ok();
}

inline Status CheckPositive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0)) {
    return Status::InvalidArgument(field, "must be finite and > 0, got " + Num(v));
  }
  return Status::Ok();
}

inline Status CheckNonNegative(const std::string& field, double v) {
  if (!(std::isfinite(v) && v >= 0)) {
    return Status::InvalidArgument(field, "must be finite and >= 0, got " + Num(v));
  }
  return Status::Ok();
}

/// A position: finite and within the workspace (point_cloud.h's kMaxCoordinate).
inline Status CheckPosition(const std::string& field, const Eigen::Vector3d& p) {
  if (!p.allFinite()) return Status::InvalidArgument(field, "coordinates must be finite");
  if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
    return Status::InvalidArgument(field, "coordinates must be within +-" + Num(kMaxCoordinate) +
                                              " m of the origin, got (" + Num(p.x()) + ", " +
                                              Num(p.y()) + ", " + Num(p.z()) + ")");
  }
  return Status::Ok();
}

/// A dimension: finite, > 0 and at most kMaxCoordinate metres.
inline Status CheckDimension(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0 && v <= kMaxCoordinate)) {
    return Status::InvalidArgument(field,
                                   "must be in (0, " + Num(kMaxCoordinate) + "] m, got " + Num(v));
  }
  return Status::Ok();
}

/// The points of a cloud: finite and within the workspace; `field` is the cloud's name.
inline Status CheckCloud(const std::string& field, const PointCloud& cloud) {
  if (const long bad = FirstNonFinitePoint(cloud); bad >= 0) {
    return Status::InvalidArgument(field + "[" + std::to_string(bad) + "]",
                                   "coordinates must be finite");
  }
  if (const long bad = FirstPointOutsideWorkspace(cloud); bad >= 0) {
    return CheckPosition(field + "[" + std::to_string(bad) + "]",
                         cloud[static_cast<std::size_t>(bad)].cast<double>());
  }
  return Status::Ok();
}

/// A rigid transform: finite, rotation orthonormal with determinant +1 (within 1e-6).
inline Status CheckRigid(const std::string& field, const Eigen::Isometry3d& t) {
  if (!t.matrix().allFinite()) return Status::InvalidArgument(field, "must be finite");
  AQUAVIS_RETURN_IF_ERROR(CheckPosition(field + ".position", t.translation()));
  const Eigen::Matrix3d r = t.linear();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(r.determinant() - 1.0) > 1e-6) {
    return Status::InvalidArgument(field, "rotation must be orthonormal with determinant +1");
  }
  return Status::Ok();
}

}  // namespace aquavis::internal

// Small helpers that format "<field>: <reason>, got <value>" errors consistently.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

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

/// A rigid transform: finite, rotation orthonormal with determinant +1 (within 1e-6).
inline Status CheckRigid(const std::string& field, const Eigen::Isometry3d& t) {
  if (!t.matrix().allFinite()) return Status::InvalidArgument(field, "must be finite");
  const Eigen::Matrix3d r = t.linear();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(r.determinant() - 1.0) > 1e-6) {
    return Status::InvalidArgument(field, "rotation must be orthonormal with determinant +1");
  }
  return Status::Ok();
}

}  // namespace aquavis::internal

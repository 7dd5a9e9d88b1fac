// The documented ranges of request fields, each checked by one function that takes the field's
// name in the caller's spelling ("optimizer.states" in the planner, "options.states" in the
// protobuf conversion), so that every layer that checks a field words the error the same way:
// "<field>: <reason>, got <value>". The planner's Validate() methods and the conversion library
// (proto/convert) both call these; a range is written once, here or in the type's Validate().
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/pose.h"
#include "aquavis/status/status.h"

namespace aquavis::checks {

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

/// Trajectory states n (start and goal included): [kMinStates, kMaxStates].
inline constexpr int kMinStates = 3;
inline constexpr int kMaxStates = 500;
/// A plan's time budget: (0, kMaxTimeBudget] seconds.
inline constexpr double kMaxTimeBudget = 3600;
/// Ipopt iterations per solve: [1, kMaxIterationCap].
inline constexpr int kMaxIterationCap = 100000;

/// OK when lo <= v <= hi, else "<field>: must be in [lo, hi], got v".
inline Status CheckIntRange(const std::string& field, long long v, long long lo, long long hi) {
  if (v < lo || v > hi) {
    return Status::InvalidArgument(field, "must be in [" + std::to_string(lo) + ", " +
                                              std::to_string(hi) + "], got " + std::to_string(v));
  }
  return Status::Ok();
}

inline Status CheckStates(const std::string& field, int states) {
  return CheckIntRange(field, states, kMinStates, kMaxStates);
}

inline Status CheckTimeBudget(const std::string& field, double seconds) {
  if (!(std::isfinite(seconds) && seconds > 0 && seconds <= kMaxTimeBudget)) {
    return Status::InvalidArgument(
        field, "must be in (0, " + Num(kMaxTimeBudget) + "] seconds, got " + Num(seconds));
  }
  return Status::Ok();
}

inline Status CheckIterationCount(const std::string& field, int iterations) {
  return CheckIntRange(field, iterations, 1, kMaxIterationCap);
}

/// A pose: its position (CheckPosition, as `<field>.position`) and a unit quaternion within 1e-6
/// (`<field>.orientation`).
inline Status CheckPose(const std::string& field, const Pose& p) {
  AQUAVIS_RETURN_IF_ERROR(CheckPosition(field + ".position", p.position));
  const double qn = p.orientation.coeffs().norm();
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-6) {
    return Status::InvalidArgument(field + ".orientation",
                                   "must be a unit quaternion, got norm " + Num(qn));
  }
  return Status::Ok();
}

}  // namespace aquavis::checks

// Rotation helpers for the optimizer: exponential map and its right Jacobian.
// R(w) = R_ref Exp(w); a perturbation R -> R (I + [d]x) of the body frame relates to the variable
// by d = J_r(w) dw, so a gradient g_d with respect to d becomes J_r(w)^T g_d with respect to w.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace aquavis::internal {

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

inline Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + Skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

/// Right Jacobian of SO(3): Exp(w + dw) ~ Exp(w) Exp(J_r(w) dw).
inline Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& w) {
  const double th2 = w.squaredNorm();
  const Eigen::Matrix3d k = Skew(w);
  if (th2 < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * k + k * k / 6.0;
  const double th = std::sqrt(th2);
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(th)) / th2 * k +
         (th - std::sin(th)) / (th2 * th) * k * k;
}

/// vee of the skew part: for tr([a]x M) = -a . Vee(M - M^T).
inline Eigen::Vector3d Vee(const Eigen::Matrix3d& s) { return {s(2, 1), s(0, 2), s(1, 0)}; }

}  // namespace aquavis::internal

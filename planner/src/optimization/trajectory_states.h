// The states a decision vector stands for (variable_layout.h), and the local coordinates every
// cost term and constraint of the trajectory problem works in.
//
// Local coordinates of a segment k: (p_k, d_k, p_{k+1}, d_{k+1}), 12 numbers, where d_i is a
// body-frame rotation perturbation R_i -> R_i (I + [d_i]x). A gradient g_d with respect to d_i
// becomes J_r(w_i)^T g_d with respect to the variable w_i (so3.h); the problem applies that chain
// rule once, so the terms never see the parameterization.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "aquavis/planner/pose.h"
#include "aquavis/planner/variable_layout.h"

namespace aquavis::internal {

struct TrajectoryStates {
  std::vector<Eigen::Vector3d> p;   ///< positions, world frame, metres
  std::vector<Eigen::Matrix3d> r;   ///< rotations, body to world
  std::vector<Eigen::Matrix3d> jr;  ///< right Jacobians of the increments (identity at the start)

  int size() const { return static_cast<int>(p.size()); }
  Pose PoseOf(int i) const;
};

/// The states of `x` (size layout.size() or at least layout.geometric()): the start pose and goal
/// position fixed, R_i = r_ref[i] Exp(w_i).
TrajectoryStates DecodeStates(const VariableLayout& layout, const double* x, const Pose& start,
                              const Eigen::Vector3d& goal,
                              const std::vector<Eigen::Matrix3d>& r_ref);

/// Gradient accumulators with respect to each state's position and body-frame perturbation.
struct StateGradient {
  explicit StateGradient(int n) : p(n, Eigen::Vector3d::Zero()), d(n, Eigen::Vector3d::Zero()) {}
  std::vector<Eigen::Vector3d> p, d;
};

using Vector12 = Eigen::Matrix<double, 12, 1>;
using Block12 = Eigen::Matrix<double, 12, 12>;

}  // namespace aquavis::internal

// The decision vector of the trajectory problem (trajectory_problem.h), one definition for every
// user (the problem, its cost terms and constraints, the solver's callers):
//   positions p_i, i = 1..n-2                                   [0, 3 (n - 2))
//   rotation increments w_i, i = 1..n-1 (R_i = R_ref,i Exp(w_i))  [3 (n - 2), 3 (n - 2) + 3 (n -
//   1)) slacks t_k >= 0, k = 0..n-2 (penalty form only)              the last n - 1
// The start pose and the goal position are fixed (no variables); the goal orientation is free.
#pragma once

namespace aquavis {

struct VariableLayout {
  int n = 0;            ///< states, start and goal included (>= 3)
  bool slacks = false;  ///< the penalty form's slack variables are present

  /// First index of p_i, or -1 for the fixed start and goal positions.
  int Position(int i) const { return (i >= 1 && i <= n - 2) ? 3 * (i - 1) : -1; }
  /// First index of w_i, or -1 for the fixed start orientation.
  int Rotation(int i) const { return (i >= 1 && i <= n - 1) ? 3 * (n - 2) + 3 * (i - 1) : -1; }
  /// Index of t_k (only when `slacks`).
  int Slack(int k) const { return geometric() + k; }
  /// Positions and rotation increments.
  int geometric() const { return 3 * (n - 2) + 3 * (n - 1); }
  int rotations_begin() const { return 3 * (n - 2); }
  int rotations_size() const { return 3 * (n - 1); }
  int size() const { return geometric() + (slacks ? n - 1 : 0); }
};

}  // namespace aquavis

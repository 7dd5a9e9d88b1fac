// The clearance constraints of the trajectory problem, one per segment (the formulas are in
// trajectory_problem.h): for the states of a decision vector, the swept-hull contacts of every
// segment (cached: Ipopt asks for values, Jacobian and Hessian at the same point), their soft
// minimum less the rotation sweep bound, its gradient and its soft-minimum curvature, in the
// segment's local coordinates (trajectory_states.h). Tested alone in
// tests/planner/cost_terms_test.cc (gradient against finite differences).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "aquavis/planner/collision_world.h"
#include "optimization/trajectory_states.h"

namespace aquavis::internal {

struct ClearanceOptions {
  double d_safe = 0.6;        ///< the robot's clearance, metres
  double margin = 0.3;        ///< obstacles beyond d_safe + margin (+ sweep) do not enter, metres
  double temperature = 0.02;  ///< beta of the soft minimum, metres
  double band = 10;           ///< contacts within band * beta of the nearest enter (> 0)
};

class ClearanceConstraints {
 public:
  /// `world` must outlive the constraints; `body_size` is the robot's box (metres).
  ClearanceConstraints(const CollisionWorld& world, const Eigen::Vector3d& body_size,
                       const ClearanceOptions& options);

  /// Makes the contacts those of x, whose first `m` values are the geometric variables; the
  /// states are asked for (decode) only when x differs from the last x seen.
  void Update(const double* x, int m, const std::function<TrajectoryStates()>& decode) const;
  /// Forgets the cached x (the reference orientations changed).
  void Invalidate() const { cached_x_.clear(); }

  /// c_k of the last Update: the soft minimum of the contacts and the cap, less delta_k.
  double value(int k) const { return clearance_[k]; }
  /// The cap d_safe + margin: c_k in open water.
  double cap() const { return cap_; }
  /// d c_k / d (p_k, d_k, p_{k+1}, d_{k+1}) at the last Update's contacts.
  Vector12 Gradient(const TrajectoryStates& s, int k) const;
  /// Adds mult / beta (E_w[g g^T] - E_w[g] E_w[g]^T) to h, g the contacts' signed-distance
  /// gradients: the soft minimum's concavity times mult = -lambda_k >= 0 (nothing without
  /// contacts).
  void AddCurvature(const TrajectoryStates& s, int k, double mult, Block12* h) const;

 private:
  // Signed-distance gradient of contact c of segment k, local coordinates.
  static Vector12 ContactGradient(const TrajectoryStates& s, int k, const ObstacleDistance& c);
  void Compute(const TrajectoryStates& s) const;

  const CollisionWorld* world_;
  Eigen::Vector3d body_size_;
  ClearanceOptions options_;
  double cap_;
  double sweep_radius_;  // r = half the body diagonal
  mutable std::vector<double> cached_x_;
  mutable std::vector<std::vector<ObstacleDistance>> contacts_;  // per segment, within reach
  mutable std::vector<double> clearance_;                        // c_k
  mutable std::vector<std::vector<double>> weight_;              // per contact, d c_k / d sd
  mutable std::vector<double> cap_weight_;                       // soft-min weight of the cap
  // Rotation sweep bound per segment (motion_clearance.h): delta = r (1 - sqrt(1 - chord / 8)),
  // chord = |R_{k+1} - R_k|_F^2 = 8 sin^2(theta / 2).
  mutable std::vector<double> sweep_;                // delta_k, metres
  mutable std::vector<double> sweep_slope_;          // d delta_k / d chord_k
  mutable std::vector<Eigen::Vector3d> sweep_axis_;  // vee(M - M^T), M = R_k^T R_{k+1}
};

}  // namespace aquavis::internal

// Ordinary least squares for the sensitivity analysis (paper, "Sensitivity Analysis"):
// K = Q^T W + b, with W the base-10 logarithms of the weights, one row per run; optionally one
// intercept per environment (fixed effects) instead of one for all, so that what differs between
// environments (their lengths, their objectives' distances) is not charged to the weights.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace aquavis::sim {

struct LinearFit {
  Eigen::VectorXd q;         ///< coefficients, one per column of W
  double b = 0;              ///< intercept (with groups: the mean of the group intercepts)
  Eigen::VectorXd b_groups;  ///< one intercept per group (empty without groups)
  Eigen::VectorXd q_se;      ///< standard errors of q (NaN with no residual degrees of freedom)
  double r2 = 0;             ///< coefficient of determination
  int samples = 0;
  int dof = 0;        ///< residual degrees of freedom: samples - coefficients - intercepts
  std::string error;  ///< "" on success; e.g. rank-deficient W

  /// q(j) / q_se(j).
  double t(int j) const { return q(j) / q_se(j); }
};

/// Fits k = W q + b (W: samples x p). Needs samples > p + 1 and W with full column rank.
LinearFit FitLinear(const Eigen::MatrixXd& w, const Eigen::VectorXd& k);

/// Fits k = W q + b_g(i), one intercept per group: group[i] in [0, groups) is row i's. Needs
/// every group present, more samples than coefficients and intercepts, and full rank.
LinearFit FitLinear(const Eigen::MatrixXd& w, const Eigen::VectorXd& k,
                    const std::vector<int>& group, int groups);

/// |t| at and above which a coefficient's sign is determined (about the 5 % level).
inline constexpr double kSignT = 2.0;
/// A coefficient's sign against a reference's: determined only where |t| >= kSignT.
enum class SignVerdict { kAgrees, kDisagrees, kUndetermined };
/// "agrees", "disagrees", "undetermined".
const char* ToString(SignVerdict verdict);
SignVerdict CompareSign(double q, double se, double reference);

}  // namespace aquavis::sim

// Ordinary least squares for the sensitivity analysis (paper, "Sensitivity Analysis"):
// K = Q^T W + b, with W the base-10 logarithms of the weights, one row per run.
#pragma once

#include <Eigen/Core>
#include <string>

namespace aquavis::sim {

struct LinearFit {
  Eigen::VectorXd q;     ///< coefficients, one per column of W
  double b = 0;          ///< intercept
  Eigen::VectorXd q_se;  ///< standard errors of q (NaN with no residual degrees of freedom)
  double r2 = 0;         ///< coefficient of determination
  int samples = 0;
  std::string error;  ///< "" on success; e.g. rank-deficient W
};

/// Fits k = W q + b (W: samples x p). Needs samples > p and W with full column rank.
LinearFit FitLinear(const Eigen::MatrixXd& w, const Eigen::VectorXd& k);

}  // namespace aquavis::sim

#include "aquavis/sim/regression.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace aquavis::sim {

LinearFit FitLinear(const Eigen::MatrixXd& w, const Eigen::VectorXd& k) {
  return FitLinear(w, k, std::vector<int>(std::size_t(w.rows()), 0), 1);
}

LinearFit FitLinear(const Eigen::MatrixXd& w, const Eigen::VectorXd& k,
                    const std::vector<int>& group, int groups) {
  LinearFit fit;
  const Eigen::Index n = w.rows(), p = w.cols(), cols = p + groups;
  fit.samples = int(n);
  if (k.size() != n || Eigen::Index(group.size()) != n || groups < 1) {
    fit.error = "the responses, groups and weights differ in length";
    return fit;
  }
  if (n <= cols) {
    fit.error = "need more samples than coefficients (" + std::to_string(n) + " for " +
                std::to_string(cols) + ")";
    return fit;
  }
  // The design: the weights, then one indicator column per group (no common intercept).
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, cols);
  x.leftCols(p) = w;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (group[std::size_t(i)] < 0 || group[std::size_t(i)] >= groups) {
      fit.error = "group " + std::to_string(group[std::size_t(i)]) + " out of range";
      return fit;
    }
    x(i, p + group[std::size_t(i)]) = 1.0;
  }
  // Column-pivoting QR: reveals a rank-deficient design (or an absent group) instead of noise.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  if (qr.rank() < cols) {
    fit.error = "the weight design is rank deficient (rank " + std::to_string(qr.rank()) + " of " +
                std::to_string(cols) + ")";
    return fit;
  }
  const Eigen::VectorXd beta = qr.solve(k);
  fit.q = beta.head(p);
  if (groups > 1) fit.b_groups = beta.tail(groups);
  fit.b = beta.tail(groups).mean();
  const Eigen::VectorXd resid = k - x * beta;
  const double ss_res = resid.squaredNorm();
  const double ss_tot = (k.array() - k.mean()).matrix().squaredNorm();
  fit.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  fit.dof = int(n - cols);
  fit.q_se = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  const double sigma2 = ss_res / double(fit.dof);
  const Eigen::MatrixXd cov = sigma2 * (x.transpose() * x).inverse();
  for (Eigen::Index i = 0; i < p; ++i) fit.q_se(i) = std::sqrt(cov(i, i));
  return fit;
}

const char* ToString(SignVerdict verdict) {
  switch (verdict) {
    case SignVerdict::kAgrees:
      return "agrees";
    case SignVerdict::kDisagrees:
      return "disagrees";
    case SignVerdict::kUndetermined:
      return "undetermined";
  }
  return "unknown";
}

SignVerdict CompareSign(double q, double se, double reference) {
  // |t| >= kSignT: the sign is determined at about the 5 % level; otherwise it says nothing.
  if (!(std::abs(q) >= kSignT * se)) return SignVerdict::kUndetermined;
  return (q > 0) == (reference > 0) ? SignVerdict::kAgrees : SignVerdict::kDisagrees;
}

}  // namespace aquavis::sim

#include "aquavis/sim/regression.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace aquavis::sim {

LinearFit FitLinear(const Eigen::MatrixXd& w, const Eigen::VectorXd& k) {
  LinearFit fit;
  const Eigen::Index n = w.rows(), p = w.cols();
  fit.samples = int(n);
  if (k.size() != n || n <= p) {
    fit.error = "need more samples than coefficients (" + std::to_string(n) + " for " +
                std::to_string(p + 1) + ")";
    return fit;
  }
  Eigen::MatrixXd x(n, p + 1);
  x.leftCols(p) = w;
  x.col(p).setOnes();
  // Column-pivoting QR: reveals a rank-deficient design instead of returning noise.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  if (qr.rank() < p + 1) {
    fit.error = "the weight design is rank deficient (rank " + std::to_string(qr.rank()) + " of " +
                std::to_string(p + 1) + ")";
    return fit;
  }
  const Eigen::VectorXd beta = qr.solve(k);
  fit.q = beta.head(p);
  fit.b = beta(p);
  const Eigen::VectorXd resid = k - x * beta;
  const double ss_res = resid.squaredNorm();
  const double ss_tot = (k.array() - k.mean()).matrix().squaredNorm();
  fit.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  const Eigen::Index dof = n - p - 1;
  fit.q_se = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  if (dof > 0) {
    const double sigma2 = ss_res / double(dof);
    const Eigen::MatrixXd cov = sigma2 * (x.transpose() * x).inverse();
    for (Eigen::Index i = 0; i < p; ++i) fit.q_se(i) = std::sqrt(cov(i, i));
  }
  return fit;
}

}  // namespace aquavis::sim

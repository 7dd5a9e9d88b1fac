#include "aquavis/sim/regression.h"

#include <gtest/gtest.h>

#include <random>

namespace aquavis::sim {
namespace {

TEST(RegressionTest, RecoversKnownCoefficientsAndIntercept) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.01);
  const Eigen::VectorXd q_true =
      (Eigen::VectorXd(6) << 0.14, 0.32, -0.24, 0.72, 0.83, -1.22).finished();
  Eigen::MatrixXd w(50, 6);
  Eigen::VectorXd k(50);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 6; ++j) w(i, j) = u(rng);
    k(i) = w.row(i).dot(q_true) + 13.48 + noise(rng);
  }
  const LinearFit fit = FitLinear(w, k);
  ASSERT_TRUE(fit.error.empty()) << fit.error;
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(fit.q(j), q_true(j), 0.02);
    EXPECT_GT(fit.q_se(j), 0.0);
    EXPECT_LT(fit.q_se(j), 0.01);
  }
  EXPECT_NEAR(fit.b, 13.48, 0.02);
  EXPECT_GT(fit.r2, 0.99);
  EXPECT_EQ(fit.samples, 50);
}

TEST(RegressionTest, ARankDeficientDesignOrTooFewSamplesIsAnError) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Random(20, 6);
  w.col(3) = 2 * w.col(1);  // two weights always varied together
  EXPECT_NE(FitLinear(w, Eigen::VectorXd::Random(20)).error.find("rank deficient"),
            std::string::npos);
  EXPECT_NE(FitLinear(Eigen::MatrixXd::Random(6, 6), Eigen::VectorXd::Random(6))
                .error.find("more samples"),
            std::string::npos);
  EXPECT_FALSE(FitLinear(Eigen::MatrixXd::Random(10, 6), Eigen::VectorXd::Random(9)).error.empty());
}

}  // namespace
}  // namespace aquavis::sim

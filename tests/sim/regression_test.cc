#include "aquavis/sim/regression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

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

// Environments that differ in their intercepts (one 12 m line, one 20 m line...) with weight sets
// drawn per environment: the fixed effects recover the coefficients and each intercept.
TEST(RegressionTest, FixedEffectsRecoverTheCoefficientsAndEachGroupsIntercept) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.01);
  const Eigen::Vector2d q_true(0.5, -1.2);
  const double offsets[] = {12.0, 20.0, 3.0};
  Eigen::MatrixXd w(60, 2);
  Eigen::VectorXd k(60);
  std::vector<int> group(60);
  for (int i = 0; i < 60; ++i) {
    group[i] = i % 3;
    // Group 1 drew larger weights: a common intercept would charge its offset to the weights.
    for (int j = 0; j < 2; ++j) w(i, j) = u(rng) + (group[i] == 1 ? 0.8 : 0.0);
    k(i) = w.row(i).dot(q_true) + offsets[group[i]] + noise(rng);
  }
  const LinearFit fe = FitLinear(w, k, group, 3);
  ASSERT_TRUE(fe.error.empty()) << fe.error;
  EXPECT_NEAR(fe.q(0), 0.5, 0.02);
  EXPECT_NEAR(fe.q(1), -1.2, 0.02);
  ASSERT_EQ(fe.b_groups.size(), 3);
  for (int g = 0; g < 3; ++g) EXPECT_NEAR(fe.b_groups(g), offsets[g], 0.03);
  EXPECT_EQ(fe.dof, 60 - 2 - 3);
  const LinearFit pooled = FitLinear(w, k);
  EXPECT_GT(std::abs(pooled.q(0) - 0.5), 0.5);  // the bias the fixed effects remove
  // A group without a row cannot be estimated.
  EXPECT_NE(FitLinear(w, k, group, 4).error.find("rank deficient"), std::string::npos);
}

// The standard errors say what they can: over many noisy data sets the true coefficient lies
// within two standard errors about 95 % of the time (binomial SE at 400 draws: 1.1 %).
TEST(RegressionTest, TwoStandardErrorsCoverTheTrueCoefficientAboutNinetyFivePercent) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.3);
  int covered = 0, total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::MatrixXd w(20, 3);
    Eigen::VectorXd k(20);
    std::vector<int> group(20);
    for (int i = 0; i < 20; ++i) {
      group[i] = i % 2;
      for (int j = 0; j < 3; ++j) w(i, j) = u(rng);
      k(i) = 0.2 * w(i, 0) - 0.4 * w(i, 1) + 0.0 * w(i, 2) + (group[i] ? 5.0 : 1.0) + noise(rng);
    }
    const LinearFit fit = FitLinear(w, k, group, 2);
    ASSERT_TRUE(fit.error.empty());
    const double truth[] = {0.2, -0.4, 0.0};
    for (int j = 0; j < 3; ++j, ++total)
      covered += std::abs(fit.q(j) - truth[j]) <= 2 * fit.q_se(j);
  }
  const double rate = double(covered) / total;
  // With 16 residual degrees of freedom, t(0.975) = 2.12: two SE cover ~94 %.
  EXPECT_GT(rate, 0.90) << rate;
  EXPECT_LT(rate, 0.98) << rate;
}

TEST(RegressionTest, ASignIsCountedOnlyWhereItIsDetermined) {
  EXPECT_EQ(CompareSign(-1.0, 0.3, -1.22), SignVerdict::kAgrees);
  EXPECT_EQ(CompareSign(1.0, 0.3, -1.22), SignVerdict::kDisagrees);
  EXPECT_EQ(CompareSign(0.02, 0.11, 0.72), SignVerdict::kUndetermined);  // issue 16's d_w
  EXPECT_EQ(CompareSign(-0.5, 0.26, 0.5), SignVerdict::kUndetermined);   // |t| = 1.9
  EXPECT_EQ(CompareSign(1.0, std::nan(""), 1.0), SignVerdict::kUndetermined);
  EXPECT_STREQ(ToString(SignVerdict::kUndetermined), "undetermined");
}

}  // namespace
}  // namespace aquavis::sim

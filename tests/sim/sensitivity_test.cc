// The sensitivity analysis (Table I) through the real aquavis-server on loopback.
#include "aquavis/sim/sensitivity.h"

#include <gtest/gtest.h>

#include "server_process.h"

namespace aquavis::sim {
namespace {

TEST(SensitivityTest, WeightSetsAreSeededAndStartAtTheDefaults) {
  const auto a = SensitivityWeightSets(7, 10), b = SensitivityWeightSets(7, 10),
             c = SensitivityWeightSets(8, 10);
  ASSERT_EQ(a.size(), 10u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a[0], kDefaultWeights);
  for (const Weights6& w : a) {
    for (int j = 0; j < 6; ++j) {
      EXPECT_GE(w[j], kDefaultWeights[j] * 0.1 - 1e-12);
      EXPECT_LE(w[j], kDefaultWeights[j] * 10 + 1e-12);
    }
  }
  const auto envs = SensitivityEnvironments();
  ASSERT_EQ(envs.size(), 5u);
  for (const BuiltinScene& e : envs) {
    EXPECT_NEAR((e.goal - e.start.position).norm(), 12.0, 1e-12) << e.name;
    EXPECT_FALSE(e.scene.feature_cloud.empty()) << e.name;
  }
  EXPECT_TRUE(envs[1].scene.obstacles.empty() && envs[1].scene.obstacle_cloud.empty());
}

TEST(SensitivityTest, TheVisibilityWeightHasThePapersSigns) {
  testing::ServerProcess server;
  client::ClientOptions o;
  o.servers = {server.address()};
  o.deadline = 60;
  std::string error;
  auto client = client::Client::Create(o, &error);
  ASSERT_NE(client, nullptr) << error;
  const SensitivityResult r = RunSensitivity(client.get(), 2021, 10);
  ASSERT_EQ(r.runs.size(), 50u);
  EXPECT_GE(r.used, 45);  // nearly every plan comes back safe from the straight line
  for (int k = 0; k < 3; ++k) {
    const LinearFit& fit = r.fits[k];
    ASSERT_TRUE(fit.error.empty()) << fit.error;
    // Table I: v_w pushes the projected points to the objectives (d_obj down) and so lengthens
    // the path and worsens the alignment; ours must agree, and clearly (two standard errors).
    const double q = fit.q(5), se = fit.q_se(5), paper = kPaperTable[k][5];
    EXPECT_EQ(q > 0, paper > 0) << kResponseNames[k] << ": " << q;
    EXPECT_GT(std::abs(q), 2 * se) << kResponseNames[k] << ": " << q << " +- " << se;
  }
}

std::unique_ptr<client::Client> ClientOf(std::vector<std::string> servers) {
  client::ClientOptions o;
  o.servers = std::move(servers);
  o.deadline = 60;
  std::string error;
  auto c = client::Client::Create(o, &error);
  EXPECT_NE(c, nullptr) << error;
  return c;
}

TEST(SensitivityTest, FannedOutAcrossTwoServersTheResultsAreTheSame) {
  // One worker each: with 2 jobs, each server plans about half (the client's round robin).
  testing::ServerProcess a({"--workers", "1"}), b({"--workers", "1"});
  const SensitivityResult one = RunSensitivity(ClientOf({a.address()}).get(), 2021, 8);
  const SensitivityResult two =
      RunSensitivity(ClientOf({a.address(), b.address()}).get(), 2021, 8, {}, 2);
  ASSERT_EQ(one.runs.size(), 40u);
  ASSERT_EQ(two.runs.size(), one.runs.size());
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    const SensitivityRun &x = one.runs[i], &y = two.runs[i];
    EXPECT_EQ(y.env, x.env);
    EXPECT_EQ(y.set, x.set);
    EXPECT_EQ(y.code, "OK") << y.message;
    EXPECT_EQ(y.outcome, x.outcome) << x.env << " " << x.set;
    // Deterministic plans: bit for bit.
    EXPECT_EQ(y.d_obj, x.d_obj) << x.env << " " << x.set;
    EXPECT_EQ(y.length, x.length) << x.env << " " << x.set;
    EXPECT_EQ(y.d_align, x.d_align) << x.env << " " << x.set;
    EXPECT_EQ(y.m, x.m) << x.env << " " << x.set;
  }
  EXPECT_EQ(two.used, one.used);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(two.fits[k].q, one.fits[k].q);
  // Both servers planned: each answered some of the 40 (the second's counter moved).
  const auto m = testing::ParseMetrics(testing::HttpGet(b.metrics_port(), "/metrics"));
  EXPECT_GE(testing::Metric(m, "aquavis_requests_total{code=\"OK\",method=\"Plan\"}"), 5);
}

}  // namespace
}  // namespace aquavis::sim

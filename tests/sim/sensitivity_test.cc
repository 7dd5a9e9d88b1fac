// The sensitivity analysis (Table I) through the real aquavis-server on loopback.
#include "aquavis/sim/sensitivity.h"

#include <gtest/gtest.h>

#include <algorithm>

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

std::unique_ptr<client::Client> ClientOf(std::vector<std::string> servers) {
  client::ClientOptions o;
  o.servers = std::move(servers);
  o.deadline = 60;
  grpc::Status error;
  auto c = client::Client::Create(o, &error);
  EXPECT_NE(c, nullptr) << error.error_message();
  return c;
}

// The batch fanned out across two servers (2 in flight) is bit for bit the batch of one server
// (on the first 2 weight sets, which are the same for any number of sets). The paper's v_w signs
// over the full 50 plans, each by two standard errors, are checked end to end by sim.experiments
// (tests/sim/experiments_test.sh), which runs that batch once.
TEST(SensitivityTest, FannedOutAcrossTwoServersTheRunsAreThoseOfOneServer) {
  testing::ServerProcess a({"--workers", "1"}), b({"--workers", "1"});
  const SensitivityResult two =
      RunSensitivity(ClientOf({a.address(), b.address()}).get(), 2021, 2, {}, 2);
  ASSERT_EQ(two.runs.size(), 10u);
  // Both servers planned (the second's counter moved).
  const auto m = testing::ParseMetrics(testing::HttpGet(b.metrics_port(), "/metrics"));
  EXPECT_GE(testing::Metric(m, "aquavis_requests_total{code=\"OK\",method=\"Plan\"}"), 2);

  const SensitivityResult one = RunSensitivity(ClientOf({a.address()}).get(), 2021, 2);
  ASSERT_EQ(one.runs.size(), 10u);
  int ok = 0;
  for (const SensitivityRun& x : one.runs) {
    const auto y = std::find_if(two.runs.begin(), two.runs.end(), [&](const SensitivityRun& z) {
      return z.env == x.env && z.set == x.set;
    });
    ASSERT_NE(y, two.runs.end());
    ok += x.safe;
    EXPECT_EQ(y->w, x.w);
    EXPECT_EQ(y->code, x.code) << y->message;
    EXPECT_EQ(y->outcome, x.outcome) << x.env << " " << x.set;
    EXPECT_EQ(y->d_obj, x.d_obj) << x.env << " " << x.set;
    EXPECT_EQ(y->length, x.length) << x.env << " " << x.set;
    EXPECT_EQ(y->d_align, x.d_align) << x.env << " " << x.set;
    EXPECT_EQ(y->m, x.m) << x.env << " " << x.set;
  }
  EXPECT_GE(ok, 9);  // nearly every plan comes back safe from the straight line
}

}  // namespace
}  // namespace aquavis::sim

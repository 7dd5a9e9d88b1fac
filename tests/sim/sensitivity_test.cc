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

}  // namespace
}  // namespace aquavis::sim

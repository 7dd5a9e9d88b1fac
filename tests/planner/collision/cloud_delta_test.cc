// ApplyChange (cloud_delta.h): the changed cloud's points, its voxel counts carried over from the
// base equal to counting the result afresh, and a plan over it equal to the plan from its points.
#include "aquavis/planner/cloud_delta.h"

#include <gtest/gtest.h>

#include <random>

#include "aquavis/planner/planner.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/scenes/hard_scenes.h"
#include "collision/voxel_boxes.h"

namespace aquavis {
namespace {

using Counted = StatusOr<internal::Occupancy>;

std::shared_ptr<const Counted> CountedMemo(const PreparedCloud& c, double v) {
  std::array<char, 40> text{};
  std::snprintf(text.data(), text.size(), "%a", v);
  return c.Peek<Counted>(std::string("occupancy ") + text.data());
}

TEST(CloudDeltaTest, CarriedVoxelCountsEqualCountingTheResultOnRandomChanges) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> u(-3, 3);
  for (int trial = 0; trial < 40; ++trial) {
    PointCloud points(2000 + rng() % 3000);
    for (auto& p : points) p = Eigen::Vector3f(u(rng), u(rng), 0.3f * u(rng));
    auto base = *PreparedCloud::Create(points, "c");
    const double v = trial % 2 ? 0.1 : 0.25;
    Scene scene;
    scene.prepared_obstacles = base;
    scene.voxel_size = v;
    ASSERT_TRUE(CollisionWorld::Create(scene).ok());  // the base's count memoized
    ASSERT_NE(CountedMemo(*base, v), nullptr);
    CloudChange change;
    for (int b = 0; b < 1 + trial % 3; ++b) {
      const Eigen::Vector3d c(u(rng), u(rng), u(rng) * 0.3);
      change.removed.emplace_back(c - Eigen::Vector3d::Constant(0.8),
                                  c + Eigen::Vector3d::Constant(0.8));
    }
    change.added.resize(rng() % 500);
    for (auto& p : change.added) p = Eigen::Vector3f(u(rng) + 4, u(rng), u(rng));
    auto changed = ApplyChange(*base, change, "scene.obstacle_cloud_delta");
    ASSERT_TRUE(changed.ok());
    // The points: the base's outside every box, in order, then the added ones.
    PointCloud expected;
    for (const auto& p : points) {
      bool in = false;
      for (const auto& b : change.removed) in = in || b.contains(p.cast<double>());
      if (!in) expected.push_back(p);
    }
    expected.insert(expected.end(), change.added.begin(), change.added.end());
    ASSERT_EQ((*changed)->points(), expected);
    const auto carried = CountedMemo(**changed, v);
    ASSERT_NE(carried, nullptr);
    const Counted fresh = internal::CountVoxels(expected, v);
    ASSERT_TRUE(carried->ok() && fresh.ok());
    EXPECT_EQ((*carried)->keys, fresh->keys) << trial;
    EXPECT_EQ((*carried)->counts, fresh->counts) << trial;
    EXPECT_EQ((*carried)->lo, fresh->lo) << trial;
    EXPECT_EQ((*carried)->hi, fresh->hi) << trial;
    EXPECT_EQ((*carried)->points, fresh->points) << trial;
  }
}

TEST(CloudDeltaTest, APlanOverAChangedCloudIsThePlanFromItsPoints) {
  const BuiltinScene cloud = SurfaceCloudForm(*MakeBuiltinScene("seabed_pillars"), 0.05, 0.1);
  auto base = *PreparedCloud::Create(cloud.scene.obstacle_cloud, "c");
  PlanRequest req;
  req.start = cloud.start;
  req.goal = cloud.goal;
  req.scene = cloud.scene;
  req.scene.obstacle_cloud.clear();
  req.scene.feature_cloud.clear();
  req.scene.prepared_obstacles = base;
  req.scene.prepared_features = base;
  req.planner.time_budget = 120;
  ASSERT_TRUE(IsSafe(Planner::Plan(req).outcome));  // memoizes the base's count
  CloudChange change;
  change.removed.emplace_back(Eigen::Vector3d(2, -3, -10), Eigen::Vector3d(4, 3, 10));
  for (int i = 0; i < 100; ++i)
    change.added.emplace_back(5.0f + 0.05f * (i % 10), 2.5f + 0.05f * (i / 10), 0.0f);
  auto changed = ApplyChange(*base, change, "d");
  ASSERT_TRUE(changed.ok());
  PlanRequest by_change = req, by_points = req;
  by_change.scene.prepared_obstacles = by_change.scene.prepared_features = *changed;
  by_points.scene.prepared_obstacles = by_points.scene.prepared_features = nullptr;
  by_points.scene.obstacle_cloud = (*changed)->points();
  by_points.scene.feature_cloud = (*changed)->points();
  const PlanResult a = Planner::Plan(by_change), b = Planner::Plan(by_points);
  ASSERT_EQ(a.outcome, b.outcome);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].position, b.trajectory[i].position);
  }
  EXPECT_EQ(a.map.voxels_out, b.map.voxels_out);
  EXPECT_EQ(a.map.voxels_in, b.map.voxels_in);
}

TEST(CloudDeltaTest, AnUnfitAddedPointIsRefusedByItsIndex) {
  auto base = *PreparedCloud::Create(PointCloud(10, Eigen::Vector3f(1, 1, 1)), "c");
  CloudChange change;
  change.added = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, std::nanf(""), 0)};
  auto bad = ApplyChange(*base, change, "scene.obstacle_cloud_delta");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "scene.obstacle_cloud_delta.added[1]: coordinates must be finite");
}

}  // namespace
}  // namespace aquavis

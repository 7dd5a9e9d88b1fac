#include "aquavis/planner/warm_starts.h"

#include <gtest/gtest.h>

namespace aquavis {
namespace {

TEST(WarmStartsTest, EveryWarmStartRunsFromTheStartToTheGoal) {
  const Pose start = Pose::FromXyzRpy(1, 2, 3, 0.3, 0.1, -0.2);
  const Eigen::Vector3d goal(9, -2, 1);
  std::vector<WarmStart> all = {{"straight", StraightWarmStart(start, goal, 25)}};
  for (WarmStart& d : DetourWarmStarts(start, goal, 2.0, 25)) all.push_back(std::move(d));
  all.push_back({"rrt", ResamplePath({start.position, {5, 5, 3}, goal}, start, 25)});
  ASSERT_EQ(all.size(), 6u);
  for (const WarmStart& w : all) {
    SCOPED_TRACE(w.name);
    ASSERT_EQ(w.trajectory.size(), 25u);
    EXPECT_TRUE(w.trajectory.front().position.isApprox(start.position));
    EXPECT_TRUE(w.trajectory.front().orientation.isApprox(start.orientation));
    EXPECT_NEAR((w.trajectory.back().position - goal).norm(), 0.0, 1e-12);
    for (const Pose& p : w.trajectory) EXPECT_NEAR(p.orientation.norm(), 1.0, 1e-12);
  }
  // Detours bulge by the amplitude halfway, each to its side.
  const Eigen::Vector3d mid = 0.5 * (start.position + goal);
  for (std::size_t k = 1; k <= 4; ++k) {
    EXPECT_NEAR((all[k].trajectory[12].position - mid).norm(), 2.0, 0.1) << all[k].name;
  }
  EXPECT_GT(all[1].trajectory[12].position.y(), mid.y());  // left of eastward travel: +y
}

TEST(WarmStartsTest, ResamplingIsEvenInArcLength) {
  const Trajectory t = ResamplePath({{0, 0, 0}, {3, 0, 0}, {3, 3, 0}}, Pose(), 7);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    EXPECT_NEAR((t[i + 1].position - t[i].position).norm(), 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace aquavis

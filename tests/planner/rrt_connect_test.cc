#include "aquavis/planner/rrt_connect.h"

#include <gtest/gtest.h>

#include <atomic>

#include "aquavis/planner/robot_model.h"
#include "aquavis/scenes/builtin_scenes.h"

namespace aquavis {
namespace {

TEST(RrtConnectTest, FindsAClearPathThroughTheNarrowPassage) {
  const BuiltinScene s = NarrowPassageScene();
  auto world = CollisionWorld::Create(s.scene);
  ASSERT_TRUE(world.ok());
  const RobotModel robot = RobotModel::Aqua2();
  // Sampling can fail within its budget; over five seeds it must not fail more than once.
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    found +=
        RrtConnect(*world, robot.body_size, robot.clearance, s.start.position, s.goal, {}, seed)
            .has_value();
  }
  EXPECT_GE(found, 4);
  auto path = RrtConnect(*world, robot.body_size, robot.clearance, s.start.position, s.goal, {}, 1);
  ASSERT_TRUE(path.has_value());
  ASSERT_GE(path->size(), 3u);  // the straight line is blocked
  EXPECT_EQ(path->front(), s.start.position);
  EXPECT_EQ(path->back(), s.goal);
  DistanceQuery q;
  q.reach = robot.clearance;
  for (std::size_t i = 0; i + 1 < path->size(); ++i) {
    const Eigen::Quaterniond r = FacingAlong((*path)[i + 1] - (*path)[i]);
    const DistanceResult d =
        world->SweptDistance(robot.body_size, Pose((*path)[i], r), Pose((*path)[i + 1], r), q);
    EXPECT_TRUE(d.empty() || d.min_distance() >= robot.clearance) << "edge " << i;
  }
  // Same seed, same path.
  auto again =
      RrtConnect(*world, robot.body_size, robot.clearance, s.start.position, s.goal, {}, 1);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*path, *again);
}

TEST(RrtConnectTest, FreeSpaceIsOneEdgeAndAStopEndsTheSearch) {
  auto empty = CollisionWorld::Create(Scene{});
  const RobotModel robot = RobotModel::Aqua2();
  auto direct = RrtConnect(*empty, robot.body_size, robot.clearance, {0, 0, 0}, {5, 0, 0}, {}, 1);
  ASSERT_TRUE(direct.has_value());
  EXPECT_EQ(direct->size(), 2u);

  const BuiltinScene s = NarrowPassageScene();
  auto world = CollisionWorld::Create(s.scene);
  std::atomic<bool> stop{true};
  EXPECT_FALSE(RrtConnect(*world, robot.body_size, robot.clearance, s.start.position, s.goal, {}, 1,
                          StopCondition::Flag(&stop))
                   .has_value());
}

}  // namespace
}  // namespace aquavis

#include "aquavis/planner/rrt_connect.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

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

// A mapped wall (an obstacle cloud, 12 x 6 m, 0.3 m thick) across the line with its one door,
// 2.4 m square, centred 4.5 m beside it: every route (the door, or round the wall's ends) crosses
// the wall's plane outside the start and goal's box grown by the 3 m bounds margin.
TEST(RrtConnectTest, FindsADoorInACloudWallFarFromTheLine) {
  Scene scene;
  scene.voxel_size = 0.1;
  for (double y = -6; y <= 6; y += 0.05) {
    for (double z = -3; z <= 3; z += 0.05) {
      if (std::abs(y - 4.5) < 1.2 && std::abs(z) < 1.2) continue;  // the door
      for (double x = 3.875; x < 4.15; x += 0.05) scene.obstacle_cloud.emplace_back(x, y, z);
    }
  }
  auto world = CollisionWorld::Create(scene);
  ASSERT_TRUE(world.ok()) << world.status().ToString();
  // The world's bounds hold the cloud's boxes.
  EXPECT_LT(world->bounds().min().y(), -5.9);
  EXPECT_GT(world->bounds().max().y(), 5.9);
  EXPECT_TRUE(CollisionWorld::Create(Scene{})->bounds().isEmpty());
  const RobotModel robot = RobotModel::Aqua2();
  const Eigen::Vector3d start(0, 0, 0), goal(8, 0, 0);
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto path = RrtConnect(*world, robot.body_size, robot.clearance, start, goal, {}, seed);
    if (!path) continue;
    ++found;
    bool crossed_outside = false;
    DistanceQuery q;
    q.reach = robot.clearance;
    for (std::size_t i = 0; i + 1 < path->size(); ++i) {
      const Eigen::Vector3d &a = (*path)[i], &b = (*path)[i + 1];
      const Eigen::Quaterniond r = FacingAlong(b - a);
      const DistanceResult d = world->SweptDistance(robot.body_size, Pose(a, r), Pose(b, r), q);
      EXPECT_TRUE(d.empty() || d.min_distance() >= robot.clearance) << "seed " << seed;
      if ((a.x() - 4) * (b.x() - 4) <= 0) {  // this edge crosses the wall's plane
        const double t = (4 - a.x()) / (b.x() - a.x());
        const Eigen::Vector3d c = a + t * (b - a);
        crossed_outside = crossed_outside || c.y() > 3.3 || std::abs(c.z()) > 3;
      }
    }
    EXPECT_TRUE(crossed_outside) << "seed " << seed;
  }
  EXPECT_GE(found, 4);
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

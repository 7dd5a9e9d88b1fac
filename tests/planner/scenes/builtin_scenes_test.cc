#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/planner/warm_starts.h"

#include <gtest/gtest.h>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/planner/trajectory_evaluator.h"

namespace aquavis {
namespace {

TEST(BuiltinScenesTest, PillarsIsDeterministicAndValid) {
  const BuiltinScene a = PillarsScene(), b = PillarsScene();
  EXPECT_TRUE(a.scene.Validate().ok());
  ASSERT_EQ(a.scene.feature_cloud.size(), b.scene.feature_cloud.size());
  for (std::size_t i = 0; i < a.scene.feature_cloud.size(); ++i) {
    ASSERT_EQ(a.scene.feature_cloud[i], b.scene.feature_cloud[i]);
  }
  EXPECT_EQ(MakeBuiltinScene("pillars")->name, "pillars");
  EXPECT_FALSE(MakeBuiltinScene("atlantis").has_value());
}

// The scene has the property the paper's Pillars experiment relies on: the straight line sees no
// objective with the level Aqua2 camera, and its three feature patches are extracted.
TEST(BuiltinScenesTest, PillarsStraightLineSeesNothingButIsSafe) {
  const BuiltinScene s = PillarsScene();
  auto world = CollisionWorld::Create(s.scene);
  ASSERT_TRUE(world.ok());
  ObjectiveMemory memory;
  ASSERT_TRUE(ExtractObjectives(s.scene.feature_cloud, {}, &memory).ok());
  ASSERT_EQ(memory.size(), 3u);
  TrajectoryEvaluator e(RobotModel::Aqua2(), *world);
  auto m = e.Evaluate(StraightLine(s.start, s.goal, 30), memory.Positions());
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->m, 0.0);
  EXPECT_TRUE(m->collision_free);
  EXPECT_NEAR(m->path_length, 12.0, 1e-9);
}

TEST(BuiltinScenesTest, StraightLineFacesTheGoal) {
  const Trajectory t = StraightLine(Pose(), Eigen::Vector3d(3, 4, 0), 6);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_NEAR((t.back().position - Eigen::Vector3d(3, 4, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((t[2].ToWorld({1, 0, 0}) - t[2].position - Eigen::Vector3d(0.6, 0.8, 0)).norm(), 0,
              1e-12);
}

}  // namespace
}  // namespace aquavis

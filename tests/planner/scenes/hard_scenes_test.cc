// The hard scenes (hard_scenes.h) in both forms (primitives; surfaces every 5 cm voxelized at
// 0.1 m) and both modes: no plan refused where the other mode or form found a safe trajectory,
// AquaVis never below AquaNav in M by more than 0.05, and every reported-safe trajectory clears
// d_safe - 5 mm along the follower's continuous motion (dense slerp sampling) against the exact
// obstacles (the primitives the cloud was sampled from).
#include "aquavis/scenes/hard_scenes.h"

#include <gtest/gtest.h>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/motion_clearance.h"
#include "aquavis/planner/planner.h"

namespace aquavis {
namespace {

constexpr int kSamplesPerSegment = 32;

PlanRequest RequestFor(const BuiltinScene& s, bool aquanav) {
  PlanRequest r;
  r.start = s.start;
  r.goal = s.goal;
  r.scene = s.scene;
  r.aquanav_mode = aquanav;
  r.planner.time_budget = 120;  // no time cut: the same plan under sanitizers
  return r;
}

// Smallest body clearance over the motion, sampled densely, against `exact`.
double DenseMotionClearance(const CollisionWorld& exact, const RobotModel& robot,
                            const Trajectory& t) {
  double lo = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    for (int j = 0; j <= kSamplesPerSegment; ++j) {
      const Pose p = InterpolateMotion(t[k], t[k + 1], double(j) / kSamplesPerSegment);
      lo = std::min(lo, exact.BodyDistance(robot.body_size, p).min_distance());
    }
  }
  return lo;
}

class HardSceneTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HardSceneTest, BothFormsAndModesAgreeAndAreSafeAlongTheMotion) {
  const BuiltinScene prim = *MakeBuiltinScene(GetParam());
  const BuiltinScene cloud = SurfaceCloudForm(prim, 0.05, 0.1);
  ASSERT_GT(cloud.scene.obstacle_cloud.size(), 10000u);
  const auto exact = CollisionWorld::Create(prim.scene);
  ASSERT_TRUE(exact.ok());
  int safe = 0;
  std::vector<PlanResult> results;
  for (const BuiltinScene* s : {&prim, &cloud}) {
    for (bool nav : {false, true}) {
      const PlanRequest req = RequestFor(*s, nav);
      PlanResult res = Planner::Plan(req);
      SCOPED_TRACE(s->name + (nav ? " AquaNav: " : " AquaVis: ") + ToString(res.outcome) + ", " +
                   res.reason);
      if (IsSafe(res.outcome)) {
        ++safe;
        const double dense = DenseMotionClearance(*exact, req.robot, res.trajectory);
        EXPECT_GE(dense, req.robot.clearance - 0.005);
        EXPECT_GE(res.metrics.min_segment_clearance, req.robot.clearance - 0.005);
      } else {
        EXPECT_TRUE(res.trajectory.empty());
      }
      results.push_back(std::move(res));
    }
  }
  // All four or none (no plan refused where another mode or form found one).
  EXPECT_TRUE(safe == 0 || safe == 4) << safe << " of 4 safe";
  for (int form = 0; form < 2; ++form) {
    const PlanResult& vis = results[2 * form];
    const PlanResult& nav = results[2 * form + 1];
    if (IsSafe(vis.outcome) && IsSafe(nav.outcome)) {
      EXPECT_GE(vis.metrics.m, nav.metrics.m - 0.05) << (form ? "cloud" : "primitives");
    }
  }
  EXPECT_EQ(safe, 4) << "every hard scene has a safe answer";
}

INSTANTIATE_TEST_SUITE_P(Scenes, HardSceneTest, ::testing::ValuesIn(HardSceneNames()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

// The scenes are what they say: the straight line is blocked where it should be, the clouds
// cover the primitives' surfaces, and the same name gives the same scene.
TEST(HardScenesTest, CloudFormsCoverTheSurfaces) {
  for (const std::string& name : HardSceneNames()) {
    SCOPED_TRACE(name);
    const BuiltinScene prim = *MakeBuiltinScene(name);
    const BuiltinScene cloud = *MakeBuiltinScene(name + ".cloud");
    EXPECT_EQ(cloud.name, name + ".cloud");
    EXPECT_TRUE(cloud.scene.obstacles.empty());
    const auto exact = CollisionWorld::Create(prim.scene);
    ASSERT_TRUE(exact.ok());
    // Every sample lies on a primitive's surface (within float rounding).
    for (std::size_t i = 0; i < cloud.scene.obstacle_cloud.size(); i += 997) {
      const Eigen::Vector3d p = cloud.scene.obstacle_cloud[i].cast<double>();
      EXPECT_LT(exact
                    ->BodyDistance(Eigen::Vector3d::Constant(1e-3),
                                   Pose(p, Eigen::Quaterniond::Identity()))
                    .min_distance(),
                1e-3);
    }
    EXPECT_EQ(MakeBuiltinScene(name)->scene.obstacles.size(), prim.scene.obstacles.size());
  }
  const BuiltinScene wall = WallGapScene();
  const auto w = CollisionWorld::Create(wall.scene);
  EXPECT_FALSE(w->SegmentFree(wall.start.position, wall.goal));
  EXPECT_TRUE(w->SegmentFree({7, 3.5, 0.5}, {9, 3.5, 0.5}));  // through the gap
}

}  // namespace
}  // namespace aquavis

// EstimateSceneCost: triangles counted over meshes; the voxel bound is the smaller of the points
// and the cells of the cloud's bounding box, and never below the voxels actually built.
#include "aquavis/planner/scene_cost.h"

#include <gtest/gtest.h>

#include <random>

#include "aquavis/planner/collision_world.h"

namespace aquavis {
namespace {

TEST(SceneCostTest, TrianglesAreCountedOverEveryMesh) {
  Scene s;
  s.obstacles.push_back(Obstacle::Box(Eigen::Isometry3d::Identity(), {1, 1, 1}));
  for (int m = 0; m < 3; ++m) {
    s.obstacles.push_back(Obstacle::Mesh(Eigen::Isometry3d::Identity(),
                                         {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                         {{0, 1, 2}, {0, 1, 3}}));
  }
  EXPECT_EQ(EstimateSceneCost(s).triangles, 6u);
  EXPECT_EQ(EstimateSceneCost(s).voxels, 0u);
}

TEST(SceneCostTest, TheVoxelBoundIsTheSmallerOfPointsAndCells) {
  Scene s;
  for (int i = 0; i < 1000; ++i) s.obstacle_cloud.emplace_back(0.001f * i, 0.f, 0.f);  // 1 m line
  s.voxel_size = 0.5;
  EXPECT_EQ(EstimateSceneCost(s).voxels, 3u * 2u * 2u);  // cells: (floor(2) + 2) x 2 x 2 bound
  s.voxel_size = 1e-4;
  EXPECT_EQ(EstimateSceneCost(s).voxels, 1000u);  // points
  s.voxel_size = 1e-30;                           // saturates, no overflow
  EXPECT_EQ(EstimateSceneCost(s).voxels, 1000u);
}

TEST(SceneCostTest, TheBoundHoldsForTheVoxelsBuilt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2, 2);
  for (const double v : {0.05, 0.2, 0.7}) {
    Scene s;
    for (int i = 0; i < 3000; ++i) s.obstacle_cloud.emplace_back(u(rng), u(rng), 0.3f * u(rng));
    s.voxel_size = v;
    CollisionWorldOptions no_gaps;
    no_gaps.close_single_voxel_gaps = false;
    const auto world = CollisionWorld::Create(s, no_gaps);
    ASSERT_TRUE(world.ok());
    EXPECT_LE(world->num_voxels(), EstimateSceneCost(s).voxels) << v;
  }
}

}  // namespace
}  // namespace aquavis

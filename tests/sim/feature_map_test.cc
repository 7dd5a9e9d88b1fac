#include "aquavis/sim/feature_map.h"

#include <gtest/gtest.h>

namespace aquavis::sim {
namespace {

TEST(FeatureMapTest, KeepsTheFirstPointOfEachVoxel) {
  FeatureMap map(0.1, 100);
  map.Add({{0.01f, 0.01f, 0.01f}, {0.05f, 0.05f, 0.05f}, {0.15f, 0.0f, 0.0f}});
  map.Add({{0.02f, 0.02f, 0.02f}, {-0.05f, 0.0f, 0.0f}});
  const auto pts = map.Points();
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_FLOAT_EQ(pts[0].x(), 0.01f);  // the first seen in voxel (0,0,0)
  EXPECT_FLOAT_EQ(pts[1].x(), 0.15f);
  EXPECT_FLOAT_EQ(pts[2].x(), -0.05f);  // floor, not truncation: voxel -1
}

TEST(FeatureMapTest, EvictsTheOldestVoxelsBeyondTheBound) {
  FeatureMap map(1.0, 3);
  for (int i = 0; i < 5; ++i) map.Add({{float(i) + 0.5f, 0.5f, 0.5f}});
  ASSERT_EQ(map.size(), 3u);
  const auto pts = map.Points();
  EXPECT_FLOAT_EQ(pts.front().x(), 2.5f);
  EXPECT_FLOAT_EQ(pts.back().x(), 4.5f);
  // An evicted voxel seen again is new again.
  map.Add({{0.6f, 0.5f, 0.5f}});
  EXPECT_FLOAT_EQ(map.Points().back().x(), 0.6f);
}

}  // namespace
}  // namespace aquavis::sim

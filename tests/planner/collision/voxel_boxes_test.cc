// The occupancy-exact merge of occupied voxels into boxes (planner/src/collision/voxel_boxes.h).
#include "collision/voxel_boxes.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace aquavis::internal {
namespace {

using Cell = std::array<std::int64_t, 3>;

std::set<Cell> Occupied(const PointCloud& cloud, double v) {
  std::set<Cell> s;
  for (const auto& p : cloud) {
    s.insert({static_cast<std::int64_t>(std::floor(double(p.x()) / v)),
              static_cast<std::int64_t>(std::floor(double(p.y()) / v)),
              static_cast<std::int64_t>(std::floor(double(p.z()) / v))});
  }
  return s;
}

// Every occupied voxel in exactly one box, no box covering a free voxel.
void ExpectExactCover(const PointCloud& cloud, double v) {
  const std::set<Cell> occ = Occupied(cloud, v);
  auto merged = VoxelizeCloud(cloud, v, true, false);
  ASSERT_TRUE(merged.ok()) << merged.status().ToString();
  EXPECT_EQ(merged->num_voxels, occ.size());
  std::set<Cell> covered;
  for (const VoxelBox& b : merged->boxes) {
    for (std::int64_t x = b.lo[0]; x <= b.hi[0]; ++x)
      for (std::int64_t y = b.lo[1]; y <= b.hi[1]; ++y)
        for (std::int64_t z = b.lo[2]; z <= b.hi[2]; ++z) {
          ASSERT_TRUE(occ.count({x, y, z})) << "box covers a free voxel";
          ASSERT_TRUE(covered.insert({x, y, z}).second) << "voxel covered twice";
        }
  }
  EXPECT_EQ(covered.size(), occ.size());
  auto single = VoxelizeCloud(cloud, v, false, false);
  ASSERT_TRUE(single.ok());
  EXPECT_EQ(single->boxes.size(), occ.size());
}

TEST(VoxelBoxesTest, RandomCloudsAreCoveredExactly) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    PointCloud c;
    const int n = 50 + int(seed) * 40;
    for (int i = 0; i < n; ++i) c.emplace_back(u(rng), 0.5f * u(rng), 0.3f * u(rng));
    ExpectExactCover(c, 0.1 + 0.02 * (seed % 5));
  }
}

TEST(VoxelBoxesTest, FlatFloorIsOneBoxAndAWallWithAHoleFewBoxes) {
  PointCloud floor;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 100; ++j) floor.emplace_back(0.05f * i, 0.05f * j, 0.01f);
  auto f = VoxelizeCloud(floor, 0.1, true, false);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->num_voxels, 100u * 50u);
  EXPECT_EQ(f->boxes.size(), 1u);
  PointCloud wall;
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 40; ++k) {
      if (i >= 10 && i < 20 && k >= 10 && k < 20) continue;  // a 1 m x 1 m hole
      wall.emplace_back(0.05f, 0.05f + 0.1f * i, 0.05f + 0.1f * k);
    }
  ExpectExactCover(wall, 0.1);
  EXPECT_LE(VoxelizeCloud(wall, 0.1, true, false)->boxes.size(), 4u);
}

TEST(VoxelBoxesTest, SparseHugeExtentsTakeTheGeneralPath) {
  // 2^21 voxels and more apart along every axis: the packed radix path cannot hold them.
  const PointCloud c = {{0, 0, 0}, {1e6f, 1e6f, 1e6f}, {-1e6f, 5, 7}, {0.01f, 0.01f, 0.01f}};
  ExpectExactCover(c, 0.1);
  EXPECT_EQ(VoxelizeCloud(c, 0.1, true, false)->num_voxels, 3u);
}

TEST(VoxelBoxesTest, DeterministicAndIndependentOfPointOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  PointCloud c;
  for (int i = 0; i < 3000; ++i) c.emplace_back(u(rng), u(rng), 0.2f * u(rng));
  PointCloud shuffled = c;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const auto a = VoxelizeCloud(c, 0.1, true, false), b = VoxelizeCloud(shuffled, 0.1, true, false);
  ASSERT_EQ(a->boxes.size(), b->boxes.size());
  for (std::size_t i = 0; i < a->boxes.size(); ++i) {
    EXPECT_EQ(a->boxes[i].lo, b->boxes[i].lo);
    EXPECT_EQ(a->boxes[i].hi, b->boxes[i].hi);
  }
}

// Closing fills exactly the free voxels between two occupied neighbours along an axis, and only
// adds: every voxel of the cloud stays occupied.
TEST(VoxelBoxesTest, ClosingFillsSingleVoxelGapsOnly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  PointCloud c;
  for (int i = 0; i < 300; ++i) c.emplace_back(u(rng), u(rng), 0.3f * u(rng));
  const double v = 0.1;
  const std::set<Cell> occ = Occupied(c, v);
  std::set<Cell> expected = occ;
  for (int pass = 0; pass < 2; ++pass) {  // the documented passes, each from the last result
    const std::set<Cell> now = expected;
    for (const Cell& k : now) {
      for (int a = 0; a < 3; ++a) {
        Cell mid = k, far = k;
        mid[a] += 1;
        far[a] += 2;
        if (!now.count(mid) && now.count(far)) expected.insert(mid);
      }
    }
  }
  auto closed = VoxelizeCloud(c, v, false, true);
  ASSERT_TRUE(closed.ok());
  std::set<Cell> got;
  for (const VoxelBox& b : closed->boxes) got.insert(b.lo);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(closed->filled, expected.size() - occ.size());
  EXPECT_GT(closed->filled, 0u);
  // A wall sampled at its voxel size with a slit of one missing column: the slit is closed and
  // the wall becomes one box.
  PointCloud wall;
  for (int j = 0; j < 30; ++j) {
    if (j == 12) continue;
    for (int k = 0; k < 30; ++k) wall.emplace_back(0.05f, 0.05f + 0.1f * j, 0.05f + 0.1f * k);
  }
  EXPECT_EQ(VoxelizeCloud(wall, v, true, false)->boxes.size(), 2u);
  EXPECT_EQ(VoxelizeCloud(wall, v, true, true)->boxes.size(), 1u);
}

TEST(VoxelBoxesTest, OverflowNamesVoxelSize) {
  const PointCloud c = {{0, 0, 0}, {1e30f, 0, 0}};
  const auto r = VoxelizeCloud(c, 1e-6, true, true);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("scene.voxel_size: ", 0), 0u) << r.status().message();
}

}  // namespace
}  // namespace aquavis::internal

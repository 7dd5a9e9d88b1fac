// Step 2b of the map interpretation (planner/src/collision/surface_closing.cc): the closing by the
// 3 x 3 x 3 voxel cube. Both implementations against the definition on random occupancies, the
// widths it closes and keeps, and what it does to a noisy surface's boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "aquavis/planner/map_interpretation.h"
#include "aquavis/planner/rng.h"
#include "collision/map_stage.h"
#include "collision/voxel_boxes.h"

namespace aquavis {
namespace {

using internal::VoxelKey;

std::vector<VoxelKey> Sorted(std::set<VoxelKey> s) {
  std::vector<VoxelKey> v(s.begin(), s.end());
  std::sort(v.begin(), v.end(), internal::VoxelBefore);
  return v;
}

// The definition: a voxel is in the closing when it is occupied or every 3 x 3 x 3 block that
// contains it holds an occupied voxel (no free block contains it).
std::vector<VoxelKey> ClosingByDefinition(const std::vector<VoxelKey>& occ) {
  const std::set<VoxelKey> in(occ.begin(), occ.end());
  VoxelKey lo = occ.front(), hi = occ.front();
  for (const VoxelKey& k : occ) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], k[a]);
      hi[a] = std::max(hi[a], k[a]);
    }
  }
  const auto block_has = [&](const VoxelKey& c) {
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (in.count({c[0] + dx, c[1] + dy, c[2] + dz}) != 0) return true;
        }
      }
    }
    return false;
  };
  std::set<VoxelKey> out;
  for (std::int64_t z = lo[2] - 1; z <= hi[2] + 1; ++z) {
    for (std::int64_t y = lo[1] - 1; y <= hi[1] + 1; ++y) {
      for (std::int64_t x = lo[0] - 1; x <= hi[0] + 1; ++x) {
        bool closed = true;
        for (int c = 0; c < 27 && closed; ++c) {
          closed = block_has({x + c % 3 - 1, y + (c / 3) % 3 - 1, z + c / 9 - 1});
        }
        if (closed) out.insert({x, y, z});
      }
    }
  }
  return Sorted(out);
}

std::vector<VoxelKey> RandomOccupancy(std::uint64_t seed, double density, std::int64_t n) {
  Rng rng(seed);
  std::set<VoxelKey> s;
  for (std::int64_t z = 0; z < n; ++z) {
    for (std::int64_t y = 0; y < n; ++y) {
      for (std::int64_t x = 0; x < n; ++x) {
        if (rng.Uniform(0, 1) < density) s.insert({x - 3, y + 5, z - 7});
      }
    }
  }
  if (s.empty()) s.insert({0, 0, 0});
  return Sorted(s);
}

TEST(SurfaceClosingTest, BothImplementationsAreTheDefinition) {
  int closed_some = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    for (const double density : {0.05, 0.2, 0.5}) {
      const std::vector<VoxelKey> occ = RandomOccupancy(seed, density, 10);
      const std::vector<VoxelKey> want = ClosingByDefinition(occ);
      std::vector<VoxelKey> grid = occ, lists = occ;
      const std::size_t added = internal::CloseSurfaces(&grid).value();
      internal::CloseSurfacesByLists(&lists);
      EXPECT_EQ(grid, want) << "seed " << seed << ", density " << density;
      EXPECT_EQ(lists, want) << "seed " << seed << ", density " << density;
      EXPECT_EQ(added, want.size() - occ.size());
      EXPECT_TRUE(
          std::includes(grid.begin(), grid.end(), occ.begin(), occ.end(), internal::VoxelBefore));
      if (added > 0) ++closed_some;
    }
  }
  EXPECT_GT(closed_some, 20);  // the cases are not trivial
}

// Two walls one voxel thick, 12 x 12 voxels, `gap` free voxels apart along x.
std::vector<VoxelKey> TwoWalls(std::int64_t gap) {
  std::set<VoxelKey> s;
  for (std::int64_t y = 0; y < 12; ++y) {
    for (std::int64_t z = 0; z < 12; ++z) {
      s.insert({0, y, z});
      s.insert({gap + 1, y, z});
    }
  }
  return Sorted(s);
}

TEST(SurfaceClosingTest, ASlitTwoVoxelsWideIsClosedAndThreeKeepsItsWidth) {
  std::vector<VoxelKey> two = TwoWalls(2);
  // Every block that contains a voxel of the slit reaches a wall, the slit's border rows
  // included: all 2 x 12 x 12 are filled, and nothing beyond the walls' ends.
  EXPECT_EQ(internal::CloseSurfaces(&two), std::optional<std::size_t>(2u * 12 * 12));
  EXPECT_EQ(two.size(), 4u * 12 * 12);
  std::vector<VoxelKey> three = TwoWalls(3);
  EXPECT_EQ(internal::CloseSurfaces(&three), std::optional<std::size_t>(0));
  EXPECT_EQ(three, TwoWalls(3));
}

TEST(SurfaceClosingTest, ConvexShapesAreUnchanged) {
  std::set<VoxelKey> box;
  for (std::int64_t z = 0; z < 4; ++z) {
    for (std::int64_t y = 0; y < 6; ++y) {
      for (std::int64_t x = 0; x < 9; ++x) box.insert({x, y, z});
    }
  }
  for (const std::vector<VoxelKey>& shape :
       {Sorted(box), Sorted({{3, 4, 5}}), Sorted({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}})}) {
    std::vector<VoxelKey> grid = shape, lists = shape;
    EXPECT_EQ(internal::CloseSurfaces(&grid), std::optional<std::size_t>(0));
    EXPECT_EQ(internal::CloseSurfacesByLists(&lists), 0u);
    EXPECT_EQ(grid, shape);
  }
  std::vector<VoxelKey> none;
  EXPECT_EQ(internal::CloseSurfaces(&none), std::optional<std::size_t>(0));
}

TEST(SurfaceClosingTest, ClustersFarApartAreClosedAsIfAlone) {
  // Two slits 10^7 voxels apart along x and 10^6 along z: a bounding box of 10^14 cells, whose
  // compressed grid is small.
  std::vector<VoxelKey> near = TwoWalls(2), far = TwoWalls(1);
  std::set<VoxelKey> both(near.begin(), near.end());
  for (VoxelKey k : far) both.insert({k[0] + 10'000'000, k[1], k[2] - 1'000'000});
  std::vector<VoxelKey> occ = Sorted(both), lists = occ;
  internal::CloseSurfacesByLists(&lists);
  ASSERT_TRUE(internal::CloseSurfaces(&near).has_value());
  ASSERT_TRUE(internal::CloseSurfaces(&far).has_value());
  std::set<VoxelKey> want(near.begin(), near.end());
  for (VoxelKey k : far) want.insert({k[0] + 10'000'000, k[1], k[2] - 1'000'000});
  EXPECT_EQ(internal::CloseSurfaces(&occ), std::optional<std::size_t>(want.size() - both.size()));
  EXPECT_EQ(occ, Sorted(want));
  EXPECT_EQ(lists, Sorted(want));
  // Random occupancies spread apart by random gaps agree with the definition too.
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    std::set<VoxelKey> s;
    for (int i = 0; i < 60; ++i) {
      const auto at = [&] { return static_cast<std::int64_t>(rng.Uniform(0, 4)) * 7; };
      s.insert({at() + static_cast<std::int64_t>(rng.Uniform(0, 3)), at(), at()});
    }
    std::vector<VoxelKey> v = Sorted(s);
    const std::vector<VoxelKey> by_definition = ClosingByDefinition(v);
    ASSERT_TRUE(internal::CloseSurfaces(&v).has_value());
    EXPECT_EQ(v, by_definition) << "seed " << seed;
  }
}

TEST(SurfaceClosingTest, AScatterBeyondTheBoundedGridClosesSingleGapsInstead) {
  // 120 pairs of points one voxel gap apart, on a diagonal 1 m a step: even compressed, the grid
  // would have ~3e8 cells.
  PointCloud cloud;
  for (int i = 0; i < 120; ++i) {
    const float c = 1.0f * static_cast<float>(i) + 0.05f;
    cloud.emplace_back(c, c, c);
    cloud.emplace_back(c + 0.2f, c, c);
  }
  std::vector<VoxelKey> keys;
  for (const Eigen::Vector3f& p : cloud) {
    keys.push_back({static_cast<std::int64_t>(std::floor(p.x() / 0.1f)),
                    static_cast<std::int64_t>(std::floor(p.y() / 0.1f)),
                    static_cast<std::int64_t>(std::floor(p.z() / 0.1f))});
  }
  std::vector<VoxelKey> sorted = Sorted({keys.begin(), keys.end()}), copy = sorted;
  EXPECT_FALSE(internal::CloseSurfaces(&copy).has_value());
  EXPECT_EQ(copy, sorted);  // unchanged
  MapInterpretation map;
  map.enabled = true;
  map.close_surfaces = true;
  const auto v = internal::VoxelizeCloud(cloud, 0.1, true, true, map);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->report.voxels_surface_closed, 0u);
  EXPECT_EQ(v->report.voxels_single_gaps, 120u);
  EXPECT_EQ(v->boxes.size(), 120u);
}

// A horizontal 6 x 6 m seabed sampled every 12 cm with 2 cm noise (the harness's combined map):
// its voxels form a ragged layer, which closing makes solid.
constexpr double kSeabedZ = -1.2;
PointCloud NoisySeabed(std::uint64_t seed) {
  Rng rng(seed);
  const auto noise = [&rng] {  // Box-Muller, 2 cm
    const double u = std::max(rng.Uniform(0, 1), 1e-300), v = rng.Uniform(0, 1);
    return 0.02 * std::sqrt(-2 * std::log(u)) * std::cos(2 * 3.14159265358979323846 * v);
  };
  PointCloud c;
  for (double x = 0; x < 6; x += 0.12) {
    for (double y = 0; y < 6; y += 0.12) {
      c.emplace_back(static_cast<float>(x + noise()), static_cast<float>(y + noise()),
                     static_cast<float>(kSeabedZ + noise()));
    }
  }
  return c;
}

TEST(SurfaceClosingTest, ANoisySurfaceBecomesFewBoxesAndStaysWithinAVoxelOfItsSamples) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PointCloud cloud = NoisySeabed(seed);
    MapInterpretation on;
    on.enabled = true;
    on.close_surfaces = true;
    MapInterpretation off = on;
    off.close_surfaces = false;
    const auto with = internal::VoxelizeCloud(cloud, 0.1, true, true, on);
    const auto without = internal::VoxelizeCloud(cloud, 0.1, true, true, off);
    ASSERT_TRUE(with.ok() && without.ok());
    EXPECT_GT(with->report.voxels_surface_closed, 0u);
    EXPECT_EQ(without->report.voxels_surface_closed, 0u);
    EXPECT_LT(3 * with->boxes.size(), without->boxes.size())
        << "seed " << seed << ": " << with->boxes.size() << " vs " << without->boxes.size();
    // Nothing added beyond one voxel of the layer the samples occupy: z voxels -14 .. -12.
    for (const internal::VoxelBox& b : with->boxes) {
      EXPECT_GE(b.lo[2], -14);
      EXPECT_LE(b.hi[2], -12);
    }
  }
}

}  // namespace
}  // namespace aquavis

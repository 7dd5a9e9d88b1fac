#include "aquavis/planner/dbscan.h"

#include <gtest/gtest.h>

#include <limits>

#include <deque>
#include <map>
#include <random>

namespace aquavis {
namespace {

// Ester et al.'s original expand-cluster formulation, written independently of the library's
// union-find so that the shared labelling code is checked too. Returns labels (-1 noise).
std::vector<int> TextbookDbscan(const PointCloud& p, double eps, int min_points) {
  const std::size_t n = p.size();
  auto region = [&](std::size_t i) {
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < n; ++j) {
      if ((p[i].cast<double>() - p[j].cast<double>()).squaredNorm() <= eps * eps) out.push_back(j);
    }
    return out;
  };
  constexpr int kUnvisited = -2, kNoise = -1;
  std::vector<int> label(n, kUnvisited);
  int cluster = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] != kUnvisited) continue;
    std::vector<std::size_t> nb = region(i);
    if (int(nb.size()) < min_points) {
      label[i] = kNoise;
      continue;
    }
    label[i] = cluster;
    std::deque<std::size_t> seeds(nb.begin(), nb.end());
    while (!seeds.empty()) {
      const std::size_t q = seeds.front();
      seeds.pop_front();
      if (label[q] == kNoise) label[q] = cluster;  // border point
      if (label[q] != kUnvisited) continue;
      label[q] = cluster;
      std::vector<std::size_t> qn = region(q);
      if (int(qn.size()) >= min_points) seeds.insert(seeds.end(), qn.begin(), qn.end());
    }
    ++cluster;
  }
  return label;
}

PointCloud RandomCloud(unsigned seed, int clusters, int per_cluster, int noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5, 5);
  std::normal_distribution<float> g(0, 0.15f);
  PointCloud c;
  for (int k = 0; k < clusters; ++k) {
    const Eigen::Vector3f centre(u(rng), u(rng), u(rng));
    for (int i = 0; i < per_cluster; ++i)
      c.push_back(centre + Eigen::Vector3f(g(rng), g(rng), g(rng)));
  }
  for (int i = 0; i < noise; ++i) c.emplace_back(u(rng), u(rng), u(rng));
  std::shuffle(c.begin(), c.end(), rng);
  return c;
}

// Core points must be partitioned identically (up to relabelling), noise must match exactly, and
// border points may go to any cluster that has a core point within eps of them.
void ExpectEquivalent(const PointCloud& p, double eps, const DbscanResult& r,
                      const std::vector<int>& ref) {
  ASSERT_EQ(r.labels.size(), ref.size());
  std::map<int, int> to_ref, from_ref;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(r.labels[i] < 0, ref[i] < 0) << "noise mismatch at " << i;
    if (!r.core[i] || r.labels[i] < 0) continue;
    auto [it, fresh] = to_ref.emplace(r.labels[i], ref[i]);
    ASSERT_EQ(it->second, ref[i]) << "core point " << i << " split differently";
    auto [it2, fresh2] = from_ref.emplace(ref[i], r.labels[i]);
    ASSERT_EQ(it2->second, r.labels[i]) << "core point " << i << " merged differently";
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (r.core[i] || r.labels[i] < 0) continue;
    bool ok = false;
    for (std::size_t j = 0; j < p.size() && !ok; ++j) {
      ok = r.core[j] && r.labels[j] == r.labels[i] &&
           (p[i].cast<double>() - p[j].cast<double>()).squaredNorm() <= eps * eps;
    }
    EXPECT_TRUE(ok) << "border point " << i << " is not within eps of a core point of its cluster";
  }
}

struct Case {
  unsigned seed;
  int clusters, per_cluster, noise;
  double eps;
  int min_points;
};

class DbscanConformance : public ::testing::TestWithParam<std::tuple<NeighborIndex, Case>> {};

TEST_P(DbscanConformance, AgreesWithTextbookDbscan) {
  const auto [index, c] = GetParam();
  const PointCloud p = RandomCloud(c.seed, c.clusters, c.per_cluster, c.noise);
  const DbscanOptions params{c.eps, c.min_points};
  auto r = Dbscan(p, params, index);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const std::vector<int> ref = TextbookDbscan(p, c.eps, c.min_points);
  ExpectEquivalent(p, c.eps, *r, ref);
  int ref_clusters = 0;
  for (int l : ref) ref_clusters = std::max(ref_clusters, l + 1);
  EXPECT_EQ(r->num_clusters, ref_clusters);
  // Every backend applies the same deterministic border rule: identical labels.
  auto brute = Dbscan(p, params, NeighborIndex::kBruteForce);
  EXPECT_EQ(r->labels, brute->labels);
  EXPECT_EQ(r->core, brute->core);
}

INSTANTIATE_TEST_SUITE_P(
    Random, DbscanConformance,
    ::testing::Combine(::testing::Values(NeighborIndex::kGrid, NeighborIndex::kPclKdTree,
                                         NeighborIndex::kBruteForce),
                       ::testing::Values(Case{1, 5, 80, 100, 0.2, 5}, Case{2, 8, 40, 300, 0.25, 4},
                                         Case{3, 3, 150, 50, 0.1, 10}, Case{4, 1, 10, 400, 0.8, 3},
                                         Case{5, 10, 30, 30, 0.3, 1},
                                         Case{6, 6, 60, 200, 0.5, 20})),
    [](const auto& info) {
      return std::string(ToString(std::get<0>(info.param))) + "_seed" +
             std::to_string(std::get<1>(info.param).seed);
    });

TEST(DbscanTest, HandComputedLineOfPoints) {
  // x = 0, 0.1, 0.2, 0.3 | 1.0, 1.1 | 3.0 with eps 0.15, min_points 3:
  // 0.1 and 0.2 have 3 neighbours (core); 0 and 0.3 are border; 1.0, 1.1 and 3.0 are noise.
  PointCloud p = {{0, 0, 0}, {0.1f, 0, 0}, {0.2f, 0, 0}, {0.3f, 0, 0},
                  {1, 0, 0}, {1.1f, 0, 0}, {3, 0, 0}};
  auto r = Dbscan(p, {0.15, 3});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->labels, (std::vector<int>{0, 0, 0, 0, -1, -1, -1}));
  EXPECT_EQ(r->core, (std::vector<std::uint8_t>{0, 1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(r->num_clusters, 1);
}

TEST(DbscanTest, DistanceExactlyEpsIsANeighbour) {
  PointCloud p = {{0, 0, 0}, {0.5f, 0, 0}};
  EXPECT_EQ(Dbscan(p, {0.5, 2})->num_clusters, 1);
  EXPECT_EQ(Dbscan(p, {0.49, 2})->num_clusters, 0);
}

// Found by tests/fuzz/dbscan_fuzz: at an eps below the coordinates' rounding step (its square
// underflows to 0) the grid's margin cells vanished and the k-d tree's float radius was 0, so
// coincident points were not neighbours. Every index must agree with the definition.
TEST(DbscanTest, CoincidentPointsAreNeighboursAtAnyEps) {
  const PointCloud p(13, Eigen::Vector3f(3, 3, 3));
  for (const double eps : {std::numeric_limits<double>::denorm_min(), 1e-200, 1e-12, 0.2}) {
    for (const NeighborIndex index :
         {NeighborIndex::kGrid, NeighborIndex::kPclKdTree, NeighborIndex::kBruteForce}) {
      const auto r = Dbscan(p, {eps, 13}, index);
      ASSERT_TRUE(r.ok()) << r.status().message();
      EXPECT_EQ(r->num_clusters, 1) << "eps " << eps << " " << ToString(index);
    }
  }
}

TEST(DbscanTest, MinPointsOneMakesEveryPointACluster) {
  PointCloud p = {{0, 0, 0}, {5, 0, 0}, {5.1f, 0, 0}};
  auto r = Dbscan(p, {0.2, 1});
  EXPECT_EQ(r->labels, (std::vector<int>{0, 1, 1}));
}

TEST(DbscanTest, EmptyCloudGivesNoClusters) {
  auto r = Dbscan({}, {0.2, 5});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->num_clusters, 0);
  EXPECT_TRUE(r->labels.empty());
}

TEST(DbscanTest, BadInputNamesTheProblem) {
  const PointCloud good = {{0, 0, 0}};
  EXPECT_EQ(Dbscan(good, {0.0, 5}).status().message(), "eps: must be finite and > 0, got 0");
  EXPECT_EQ(Dbscan(good, {-1.0, 5}).status().message(), "eps: must be finite and > 0, got -1");
  EXPECT_EQ(Dbscan(good, {std::nan(""), 5}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Dbscan(good, {0.2, 0}).status().message(), "min_points: must be >= 1, got 0");
  PointCloud bad = {{0, 0, 0}, {1, 1, 1}, {0, std::numeric_limits<float>::infinity(), 0}};
  EXPECT_EQ(Dbscan(bad, {0.2, 5}).status().message(), "points[2]: coordinates must be finite");
  bad[2] = {std::nanf(""), 0, 0};
  for (NeighborIndex idx :
       {NeighborIndex::kGrid, NeighborIndex::kPclKdTree, NeighborIndex::kBruteForce}) {
    EXPECT_EQ(Dbscan(bad, {0.2, 5}, idx).status().message(),
              "points[2]: coordinates must be finite");
  }
  // A grid too fine for the extent is an error, not a wrong answer...
  PointCloud huge = {{0, 0, 0}, {1e6f, 1e6f, 1e6f}};
  EXPECT_EQ(Dbscan(huge, {1e-3, 2}).status().message(),
            "eps: too small for the cloud's extent (more than 9e18 grid cells)");
  // ...while a long thin one is fine.
  PointCloud wide = {{0, 0, 0}, {1e6f, 0, 0}, {1e-4f, 0, 0}};
  EXPECT_EQ(Dbscan(wide, {1e-3, 2})->labels, (std::vector<int>{0, -1, 0}));
}

TEST(DbscanTest, DeterministicAcrossRuns) {
  const PointCloud p = RandomCloud(42, 6, 100, 100);
  EXPECT_EQ(Dbscan(p, {0.2, 5})->labels, Dbscan(p, {0.2, 5})->labels);
}

}  // namespace
}  // namespace aquavis

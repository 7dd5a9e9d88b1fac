// The candidate broadphase (planner/src/collision/aabb_grid.h) against a brute-force overlap test:
// every object that meets the query box reported exactly once, none other, for boxes of every size
// (cells, many cells, the list of large ones, points) and queries inside, across and outside the
// grid, touching boxes exactly at their faces.
#include "collision/aabb_grid.h"

#include <gtest/gtest.h>

#include <map>

#include "aquavis/planner/rng.h"

namespace aquavis::internal {
namespace {

bool Meets(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
           const Eigen::Vector3d& b1) {
  return (a0.array() <= b1.array()).all() && (b0.array() <= a1.array()).all();
}

Eigen::Vector3d Point(Rng* r, double lo, double hi) {
  return {r->Uniform(lo, hi), r->Uniform(lo, hi), r->Uniform(lo, hi)};
}

void ExpectSameAsBruteForce(const AabbGrid& grid, const std::vector<Eigen::Vector3d>& lo,
                            const std::vector<Eigen::Vector3d>& hi, const Eigen::Vector3d& q0,
                            const Eigen::Vector3d& q1) {
  std::map<std::size_t, int> seen;
  grid.ForEachOverlap(q0, q1, [&](std::size_t i) { ++seen[i]; });
  for (std::size_t i = 0; i < lo.size(); ++i) {
    const bool want = Meets(lo[i], hi[i], q0, q1);
    const int got = seen.count(i) ? seen[i] : 0;
    ASSERT_EQ(got, want ? 1 : 0) << "object " << i << " [" << lo[i].transpose() << "] - ["
                                 << hi[i].transpose() << "], query [" << q0.transpose() << "] - ["
                                 << q1.transpose() << "]";
  }
}

TEST(AabbGridTest, ReportsEveryOverlapOnceAndNothingElse) {
  Rng r(11);
  std::vector<Eigen::Vector3d> lo, hi;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d c = Point(&r, -20, 20);
    const double kind = r.Uniform(0, 1);
    // Voxel-sized, a few cells, points, and a few very large (the list beyond 512 cells).
    const double e = kind < 0.6 ? r.Uniform(0.05, 0.3)
                                : (kind < 0.9 ? r.Uniform(0.3, 3) : (kind < 0.97 ? 0 : 15));
    const Eigen::Vector3d half(e * r.Uniform(0.2, 1), e * r.Uniform(0.2, 1), e * r.Uniform(0.2, 1));
    lo.push_back(c - half);
    hi.push_back(c + half);
  }
  const AabbGrid grid(lo, hi);
  EXPECT_GT(grid.big_objects(), 0U);
  for (int q = 0; q < 400; ++q) {
    const Eigen::Vector3d c = Point(&r, -30, 30);
    const Eigen::Vector3d half = Point(&r, 0, q % 10 == 0 ? 25 : 3);
    ExpectSameAsBruteForce(grid, lo, hi, c - half, c + half);
  }
  // Queries that touch a box exactly on a face, from either side.
  for (int q = 0; q < 200; ++q) {
    const std::size_t i = std::size_t(r.Uniform(0, double(lo.size())));
    const int axis = q % 3;
    Eigen::Vector3d q0 = lo[i] - Eigen::Vector3d::Constant(0.5), q1 = hi[i];
    q1[axis] = lo[i][axis];  // the query's top face on the box's bottom face
    ExpectSameAsBruteForce(grid, lo, hi, q0, q1);
    q0 = lo[i];
    q0[axis] = hi[i][axis];
    q1 = hi[i] + Eigen::Vector3d::Constant(0.5);
    ExpectSameAsBruteForce(grid, lo, hi, q0, q1);
  }
  // Everything, and nothing.
  ExpectSameAsBruteForce(grid, lo, hi, Eigen::Vector3d::Constant(-1e4),
                         Eigen::Vector3d::Constant(1e4));
  ExpectSameAsBruteForce(grid, lo, hi, Eigen::Vector3d::Constant(500),
                         Eigen::Vector3d::Constant(600));
}

TEST(AabbGridTest, AFlatOrSingleSceneAndAnEmptyOneWork) {
  // A seabed of thin tiles 1 km across: the grid widens its cells to stay within its bound.
  std::vector<Eigen::Vector3d> lo, hi;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      lo.emplace_back(10.0 * i - 500, 10.0 * j - 500, -1.0);
      hi.emplace_back(10.0 * i - 490, 10.0 * j - 490, -0.9);
    }
  }
  const AabbGrid grid(lo, hi);
  EXPECT_GE(grid.cell(), AabbGrid::kMinCell);
  Rng r(3);
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector3d c = Point(&r, -600, 600);
    const Eigen::Vector3d half = Point(&r, 0, 30);
    ExpectSameAsBruteForce(grid, lo, hi, c - half, c + half);
  }
  const AabbGrid one({Eigen::Vector3d(1, 2, 3)}, {Eigen::Vector3d(1, 2, 3)});
  ExpectSameAsBruteForce(one, {Eigen::Vector3d(1, 2, 3)}, {Eigen::Vector3d(1, 2, 3)},
                         Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  const AabbGrid none({}, {});
  int calls = 0;
  none.ForEachOverlap(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(),
                      [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace aquavis::internal

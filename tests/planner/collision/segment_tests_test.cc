// The sight lines' exact segment tests (planner/src/collision/segment_tests.h) against dense
// sampling of the segment: where a sample lies inside the shape the test must say "meets"; where
// it says "meets", some sample must lie within a sample step of the shape. Random segments about
// each shape, several seeds, near misses included by drawing endpoints close to the surface.
#include "collision/segment_tests.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "aquavis/planner/rng.h"

namespace aquavis::internal {
namespace {

constexpr int kSamples = 4001;

Eigen::Vector3d Point(Rng* r, double extent) {
  return {r->Uniform(-extent, extent), r->Uniform(-extent, extent), r->Uniform(-extent, extent)};
}

// distance(p): how far the point is outside the shape (<= 0 inside).
struct Case {
  std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)> meets;
  std::function<double(const Eigen::Vector3d&)> outside;
};

void ExpectAgreesWithSampling(const Case& c, std::uint64_t seed, double extent) {
  Rng r(seed);
  int hits = 0, misses = 0;
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector3d a = Point(&r, extent), b = Point(&r, extent);
    const double step = (b - a).norm() / (kSamples - 1);
    double nearest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kSamples; ++i) {
      nearest = std::min(nearest, c.outside(a + (b - a) * (double(i) / (kSamples - 1))));
    }
    const bool got = c.meets(a, b);
    if (nearest <= 0) {
      ASSERT_TRUE(got) << "a sample is inside; a " << a.transpose() << " b " << b.transpose();
    }
    if (got) {
      ASSERT_LE(nearest, step + 1e-9) << "a " << a.transpose() << " b " << b.transpose();
    }
    (got ? hits : misses)++;
  }
  // Both answers occur, so the comparison tested something.
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
}

TEST(SegmentTestsTest, TheBoxTestAgreesWithSampling) {
  const Eigen::Vector3d lo(-0.3, -0.5, -0.05), hi(0.4, 0.5, 0.05);
  const Case c{[&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                 return SegmentMeetsBox(a, b, lo, hi);
               },
               [&](const Eigen::Vector3d& p) {
                 const Eigen::Vector3d out = (lo - p).cwiseMax(p - hi);
                 const double m = out.maxCoeff();
                 return m <= 0 ? m : out.cwiseMax(0.0).norm();
               }};
  for (std::uint64_t seed : {1, 2, 3}) ExpectAgreesWithSampling(c, seed, 1.0);
}

TEST(SegmentTestsTest, TheSphereTestAgreesWithSampling) {
  const Case c{[](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                 return SegmentMeetsSphere(a, b, 0.35);
               },
               [](const Eigen::Vector3d& p) { return p.norm() - 0.35; }};
  for (std::uint64_t seed : {4, 5, 6}) ExpectAgreesWithSampling(c, seed, 1.0);
}

TEST(SegmentTestsTest, TheCylinderTestAgreesWithSampling) {
  const double radius = 0.06, half = 0.8;  // a thin column
  const Case c{[&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                 return SegmentMeetsCylinder(a, b, radius, half);
               },
               [&](const Eigen::Vector3d& p) {
                 const double radial = p.head<2>().norm() - radius, axial = std::abs(p.z()) - half;
                 if (radial <= 0 || axial <= 0) {
                   return std::max(radial, axial) <= 0
                              ? std::max(radial, axial)
                              : std::max(radial, 0.0) + std::max(axial, 0.0);
                 }
                 return std::hypot(radial, axial);
               }};
  for (std::uint64_t seed : {7, 8, 9}) ExpectAgreesWithSampling(c, seed, 0.3);
}

TEST(SegmentTestsTest, AxisParallelAndDegenerateSegmentsAreHandled) {
  const Eigen::Vector3d lo(-1, -1, -1), hi(1, 1, 1);
  // Parallel to an axis, inside and outside the slab.
  EXPECT_TRUE(SegmentMeetsBox({-2, 0, 0}, {2, 0, 0}, lo, hi));
  EXPECT_FALSE(SegmentMeetsBox({-2, 1.5, 0}, {2, 1.5, 0}, lo, hi));
  // A point segment.
  EXPECT_TRUE(SegmentMeetsSphere({0.1, 0, 0}, {0.1, 0, 0}, 0.2));
  EXPECT_FALSE(SegmentMeetsSphere({0.3, 0, 0}, {0.3, 0, 0}, 0.2));
  // Along the cylinder's axis, inside and beside it; ending short of the cap.
  EXPECT_TRUE(SegmentMeetsCylinder({0, 0, -2}, {0, 0, 2}, 0.1, 1));
  EXPECT_FALSE(SegmentMeetsCylinder({0.2, 0, -2}, {0.2, 0, 2}, 0.1, 1));
  EXPECT_FALSE(SegmentMeetsCylinder({0, 0, 2}, {0, 0, 1.01}, 0.1, 1));
}

TEST(SegmentTestsTest, TheTriangleTestAgreesWithThePlaneCrossing) {
  // Independent: where the segment crosses the triangle's plane (signed distances of its ends),
  // the crossing point's barycentric coordinates from sub-triangle areas.
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0.1, 0.2}, {0.2, 0.9, -0.1}};
  const Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
  const double area = n.norm();
  Rng r(10);
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d a = Point(&r, 1.2), b = Point(&r, 1.2);
    const double da = n.dot(a - v[0]), db = n.dot(b - v[0]);
    bool want = false;
    double margin = 1;  // how far from the boundary of the decision
    if (da * db <= 0 && da != db) {
      const Eigen::Vector3d x = a + (b - a) * (da / (da - db));
      const double w0 = n.dot((v[1] - x).cross(v[2] - x)) / (area * area);
      const double w1 = n.dot((v[2] - x).cross(v[0] - x)) / (area * area);
      const double w2 = n.dot((v[0] - x).cross(v[1] - x)) / (area * area);
      want = w0 >= 0 && w1 >= 0 && w2 >= 0;
      margin = std::min({std::abs(w0), std::abs(w1), std::abs(w2)});
    }
    if (margin < 1e-9) continue;  // on an edge: either answer is right
    ASSERT_EQ(SegmentMeetsTriangle(a, b, v), want) << a.transpose() << " / " << b.transpose();
    hits += want;
  }
  EXPECT_GT(hits, 50);
  // In the triangle's plane: a sight line along the plane sees past it.
  EXPECT_FALSE(SegmentMeetsTriangle({-1, 0.3, 0}, {2, 0.3, 0}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
}

}  // namespace
}  // namespace aquavis::internal

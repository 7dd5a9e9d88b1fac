// The independent distance routine against closed forms: separated boxes (aligned and rotated),
// spheres, cylinders (side, cap and rim), triangles, overlaps, and a thousand random boxes against
// points, where the exact distance is the clamped point.
#include "convex_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aquavis::property {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d RotZ(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

void ExpectDistance(const Convex& a, const Convex& b, double expected) {
  const DistanceBounds d = ConvexDistance(a, b);
  EXPECT_LE(d.lower, expected + 1e-9);
  EXPECT_GE(d.upper, expected - 1e-9);
  EXPECT_NEAR(d.upper, expected, 2e-7);
  // Symmetric.
  const DistanceBounds r = ConvexDistance(b, a);
  EXPECT_NEAR(r.upper, expected, 2e-7);
}

TEST(ConvexDistanceTest, Boxes) {
  const Convex a = Convex::Box(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(2, 2, 2));
  ExpectDistance(a, Convex::Box({5, 0, 0}, Matrix3d::Identity(), {2, 2, 2}), 3.0);
  ExpectDistance(a, Convex::Box({5, 0, 0}, RotZ(M_PI / 4), {2, 2, 2}), 4.0 - std::sqrt(2.0));
  ExpectDistance(a, Convex::Box({3, 3, 3}, Matrix3d::Identity(), {2, 2, 2}), std::sqrt(3.0));
  ExpectDistance(a, Convex::Box({1.5, 0.3, 0}, RotZ(0.3), {2, 2, 2}), 0.0);  // overlapping
}

TEST(ConvexDistanceTest, SpheresAndCylinders) {
  const Convex box = Convex::Box(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(2, 2, 2));
  ExpectDistance(box, Convex::Sphere({0, 0, 5}, 1), 3.0);
  const Convex cyl = Convex::Cylinder(Vector3d::Zero(), Matrix3d::Identity(), 1, 2);
  ExpectDistance(cyl, Convex::Sphere({3, 0, 0}, 0.5), 1.5);           // side
  ExpectDistance(cyl, Convex::Sphere({0.2, 0, 4}, 0.5), 2.5);         // cap
  ExpectDistance(cyl, Convex::Sphere({2, 0, 2}, 0), std::sqrt(2.0));  // rim
  const Matrix3d lying = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  ExpectDistance(Convex::Cylinder({0, 0, 0}, lying, 1, 4), Convex::Sphere({0, 0, 3}, 1), 1.0);
}

TEST(ConvexDistanceTest, Triangles) {
  const Convex t = Convex::Triangle({0, 0, 0}, {2, 0, 0}, {0, 2, 0});
  ExpectDistance(t, Convex::Sphere({0.5, 0.5, 2}, 0.5), 1.5);         // above the face
  ExpectDistance(t, Convex::Sphere({-1, -1, 0}, 0), std::sqrt(2.0));  // off a vertex
  ExpectDistance(t, Convex::Box({0.5, 0.5, 0}, Matrix3d::Identity(), {0.2, 0.2, 0.2}), 0.0);
}

// A direction almost along a cylinder's axis once put the support point outside the cylinder
// (rounding noise taken as the radial direction), and GJK then reported distances 17 cm short.
TEST(ConvexDistanceTest, RandomCylindersAgainstPointsMatchTheClosedForm) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const double r = 0.1 + std::abs(u(rng)), h = 0.1 + std::abs(u(rng));
    const Vector3d centre(u(rng), u(rng), u(rng));
    // Half the points just off the axis beyond a cap, where the bug was.
    Vector3d local = 3 * Vector3d(u(rng), u(rng), u(rng));
    if (i % 2 == 0)
      local = Vector3d(1e-9 * u(rng), 1e-9 * u(rng),
                       (h + 0.5 + std::abs(u(rng))) * (u(rng) < 0 ? -1 : 1));
    const Vector3d p = centre + q * local;
    const double radial = std::max(0.0, std::hypot(local.x(), local.y()) - r);
    const double axial = std::max(0.0, std::abs(local.z()) - h);
    const double exact = std::hypot(radial, axial);
    const DistanceBounds d = ConvexDistance(
        Convex::Cylinder(centre, q.toRotationMatrix(), r, 2 * h), Convex::Sphere(p, 0));
    ASSERT_LE(d.lower, exact + 1e-9) << i;
    ASSERT_GE(d.upper, exact - 1e-9) << i;
    ASSERT_LE(d.upper - d.lower, 2e-7) << i;
  }
}

TEST(ConvexDistanceTest, RandomBoxesAgainstPointsMatchTheClampedPoint) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const Vector3d size(0.1 + 2 * std::abs(u(rng)), 0.1 + 2 * std::abs(u(rng)),
                        0.1 + 2 * std::abs(u(rng)));
    const Vector3d centre(u(rng), u(rng), u(rng));
    const Vector3d p = 4 * Vector3d(u(rng), u(rng), u(rng));
    const Vector3d local = q.toRotationMatrix().transpose() * (p - centre);
    const Vector3d clamped = local.cwiseMax(-size / 2).cwiseMin(size / 2);
    const double exact = (local - clamped).norm();
    const DistanceBounds d =
        ConvexDistance(Convex::Box(centre, q.toRotationMatrix(), size), Convex::Sphere(p, 0));
    ASSERT_LE(d.lower, exact + 1e-9) << i;
    ASSERT_GE(d.upper, exact - 1e-9) << i;
    ASSERT_LE(d.upper - d.lower, 2e-7) << i;
  }
}

// A small body slightly tilted over a 24 m slab (a seabed): the lowest corner's height. Nearly
// flat simplices of such far support points once read as "origin inside" (distance 0).
TEST(ConvexDistanceTest, ASmallTiltedBoxOverAHugeSlabIsItsLowestCornersHeight) {
  {  // the case found by tests/property/degraded_maps (ledge, holes), bit for bit
    const Eigen::Quaterniond q(0x1.fffc4cb2dacccp-1, 0x1.d21ed4c44638fp-16, -0x1.51ad6438cfc34p-8,
                               0x1.666fa48661693p-8);
    const Vector3d c(0x1.fa1b6bd9a2158p-1, 0x1.115d390c21ee1p-6, -0x1.0934756b586fep-8);
    const DistanceBounds d =
        ConvexDistance(Convex::Box(c, q.toRotationMatrix(), {0.65, 0.45, 0.13}),
                       Convex::Box({8, 0, -1.2}, Matrix3d::Identity(), {24, 12, 0.4}));
    EXPECT_GT(d.upper, 0.9);
  }
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> u(-1, 1);
  const Convex slab = Convex::Box({8, 0, -1.2}, Matrix3d::Identity(), {24, 12, 0.4});
  const Vector3d body(0.65, 0.45, 0.13);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(1, 0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)).normalized();
    const Vector3d c(8 + 4 * u(rng), 2 * u(rng), 0.05 * u(rng));
    const Matrix3d r = q.toRotationMatrix();
    double lowest = INFINITY;
    for (int k = 0; k < 8; ++k) {
      const Vector3d corner((k & 1 ? 0.5 : -0.5) * body.x(), (k & 2 ? 0.5 : -0.5) * body.y(),
                            (k & 4 ? 0.5 : -0.5) * body.z());
      lowest = std::min(lowest, (c + r * corner).z());
    }
    const DistanceBounds d = ConvexDistance(Convex::Box(c, r, body), slab);
    ASSERT_NEAR(d.upper, lowest + 1.0, 2e-7) << "case " << i;
    ASSERT_LE(d.lower, lowest + 1.0 + 1e-9) << "case " << i;
  }
}

}  // namespace
}  // namespace aquavis::property

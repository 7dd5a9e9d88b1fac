// objective_points.h: the representative points' checks, the farthest-point subsample and the
// surface normals.
#include "aquavis/planner/objective_points.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/rng.h"

namespace aquavis {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

double AngleDeg(const V& a, const V& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / kPi;
}

// A tilted plane patch, 4 cm apart with 5 mm of noise along its normal: the normals found at
// its points are the plane's within 2 degrees, unit, with their largest component positive.
TEST(ObjectivePointsTest, APlanesNormalsAreItsOwn) {
  Rng rng(31);
  const V n = V(0.3, -0.8, 0.5).normalized();
  const V u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<V> cloud;
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      cloud.push_back(V(1, 2, 3) + 0.04 * i * u + 0.04 * j * v + rng.Uniform(-0.005, 0.005) * n);
    }
  }
  const std::vector<V> at = {cloud[0], cloud[220], cloud[440]};
  const std::vector<V> normals = SurfaceNormals(cloud, at, 0.2);
  ASSERT_EQ(normals.size(), at.size());
  for (const V& m : normals) {
    EXPECT_NEAR(m.norm(), 1.0, 1e-9);
    EXPECT_LT(AngleDeg(m, n), 2.0);
    EXPECT_GT(m.y(), 0.0) << "the largest component (-0.8 in the plane's normal) turned positive";
  }
}

// Points all round a cylinder (radius 0.41 m): the normal at each is radial within 10 degrees.
TEST(ObjectivePointsTest, ARingsNormalsAreRadial) {
  std::vector<V> cloud;
  for (int a = 0; a < 64; ++a) {
    for (int k = 0; k < 15; ++k) {
      const double t = 2 * kPi * a / 64;
      cloud.emplace_back(0.41 * std::cos(t), 0.41 * std::sin(t), 0.04 * k);
    }
  }
  const std::vector<V> at = {cloud[7], cloud[7 * 15 + 7], cloud[40 * 15 + 3]};
  const std::vector<V> normals = SurfaceNormals(cloud, at, 0.2);
  for (std::size_t k = 0; k < at.size(); ++k) {
    EXPECT_LT(AngleDeg(normals[k], V(at[k].x(), at[k].y(), 0)), 10.0) << k;
  }
}

// No surface, no normal: a line of points, a blob, too few neighbours.
TEST(ObjectivePointsTest, WhatIsNoSurfaceHasNoNormal) {
  Rng rng(32);
  std::vector<V> line, blob, few;
  for (int i = 0; i < 40; ++i) line.emplace_back(0.01 * i, 0.02 * i, 0);
  for (int i = 0; i < 400; ++i) {
    blob.emplace_back(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  }
  for (int i = 0; i < int(kMinNormalPoints) - 1; ++i) few.emplace_back(0.02 * i, 0.01 * (i % 2), 0);
  EXPECT_TRUE(SurfaceNormals(line, {line[20]}, 0.2)[0].isZero(0));
  EXPECT_TRUE(SurfaceNormals(blob, {V::Zero()}, 0.2)[0].isZero(0));
  EXPECT_TRUE(SurfaceNormals(few, {few[0]}, 0.2)[0].isZero(0));
}

TEST(ObjectivePointsTest, BadNormalsAreRefusedWithTheirField) {
  const std::vector<V> points = {V(0, 0, 0), V(1, 0, 0)};
  EXPECT_TRUE(CheckObjectivePoints("o.points", points, "o.normals", {}).ok());
  EXPECT_TRUE(CheckObjectivePoints("o.points", points, "o.normals", {V::UnitZ(), V::Zero()}).ok());
  EXPECT_EQ(CheckObjectivePoints("o.points", points, "o.normals", {V::UnitZ()}).message(),
            "o.normals: has 1 normals for 2 points (empty or one each)");
  EXPECT_EQ(
      CheckObjectivePoints("o.points", points, "o.normals", {V::UnitZ(), V(0, 2, 0)}).message(),
      "o.normals[1]: must be a unit vector or zero (no normal), got length 2");
  EXPECT_EQ(
      CheckObjectivePoints("o.points", points, "o.normals", {V(NAN, 0, 0), V::UnitZ()}).message(),
      "o.normals[0]: must be a unit vector or zero (no normal), got length nan");
}

// Extraction carries a normal per representative point: features on a wall (the plane x = 2)
// give normals along x.
TEST(ObjectivePointsTest, ExtractedObjectivesCarryTheirSurfacesNormals) {
  PointCloud features;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) features.emplace_back(2.0f, 0.04f * float(i), 0.04f * float(j));
  }
  const StatusOr<ExtractionResult> r = ExtractObjectives(features, {}, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->objectives.size(), 1u);
  const ObjectivePoints& o = r->objectives[0];
  ASSERT_EQ(o.normals.size(), o.points.size());
  ASSERT_FALSE(o.points.empty());
  for (const V& m : o.normals) EXPECT_LT(AngleDeg(m, V::UnitX()), 1.0);
}

}  // namespace
}  // namespace aquavis

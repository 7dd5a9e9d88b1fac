#include "aquavis/sim/lidar.h"

#include <gtest/gtest.h>

#include <cmath>

namespace aquavis::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Obstacle Wall(double x, double thickness = 0.2) {
  return Obstacle::Box(Eigen::Isometry3d(Eigen::Translation3d(x, 0, 0)),
                       Eigen::Vector3d(thickness, 20, 20));
}

FeatureRegion Everywhere(std::size_t obstacle) {
  return {obstacle,
          Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-100), Eigen::Vector3d::Constant(100))};
}

TEST(LidarTest, HasTheAqua2FieldOfViewAndResolution) {
  const Lidar lidar;
  ASSERT_EQ(lidar.rays(), 100 * 75);
  double max_az = 0, max_el = 0;
  for (const Eigen::Vector3d& d : lidar.directions()) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    max_az = std::max(max_az, std::abs(std::atan2(d.y(), d.x())));
    max_el = std::max(max_el, std::abs(std::asin(d.z())));
  }
  EXPECT_NEAR(max_az, 60 * kDeg, 1e-9);
  EXPECT_NEAR(max_el, 45 * kDeg, 1e-9);
}

TEST(LidarTest, AFeatureWallAheadReturnsPointsOnItsFaceWithinRange) {
  SimScene scene;
  scene.obstacles = {Wall(3.0)};
  scene.features = {Everywhere(0)};
  const Pose body;  // at the origin, facing +x; the sensor looks 40 degrees down
  const PointCloud pts = Lidar().Scan(scene, body);
  ASSERT_GT(pts.size(), 1000u);
  for (const Eigen::Vector3f& p : pts) {
    EXPECT_NEAR(p.x(), 2.9, 1e-4);  // the near face of the 0.2 m thick wall
    EXPECT_LE(p.cast<double>().norm(), 6.0 + 1e-6);
  }
  // The 40-degree tilt: the top corner rays of the frustum rise 0.314 per 0.726 forward (the
  // sensor-frame corner (cos45 cos60, cos45 sin60, sin45) pitched down 40 degrees), so on the
  // face at x = 2.9 the highest point is at z = 2.9 * 0.314 / 0.726 = 1.25; the lowest rays look
  // steeply down and end on the wall's lower part.
  float lo = 1e9f, hi = -1e9f;
  for (const Eigen::Vector3f& p : pts) lo = std::min(lo, p.z()), hi = std::max(hi, p.z());
  const double top_x = std::cos(40 * kDeg) * std::cos(45 * kDeg) * std::cos(60 * kDeg) +
                       std::sin(40 * kDeg) * std::sin(45 * kDeg);
  const double top_z = -std::sin(40 * kDeg) * std::cos(45 * kDeg) * std::cos(60 * kDeg) +
                       std::cos(40 * kDeg) * std::sin(45 * kDeg);
  EXPECT_NEAR(hi, 2.9 * top_z / top_x, 0.05);
  EXPECT_LT(lo, -3.0f);
}

TEST(LidarTest, NothingBeyondTheRangeOrOutsideTheFieldOfView) {
  SimScene far;
  far.obstacles = {Wall(6.5)};
  far.features = {Everywhere(0)};
  EXPECT_TRUE(Lidar().Scan(far, Pose()).empty());
  SimScene behind;
  behind.obstacles = {Wall(-2.0)};
  behind.features = {Everywhere(0)};
  EXPECT_TRUE(Lidar().Scan(behind, Pose()).empty());
}

TEST(LidarTest, OnlyFeatureRichRegionsReturnPoints) {
  SimScene scene;
  // A featureless wall in front and, beside it, one with features only on a 1 m patch.
  scene.obstacles = {
      Obstacle::Box(Eigen::Isometry3d(Eigen::Translation3d(3, -3, 0)), Eigen::Vector3d(0.2, 6, 20)),
      Obstacle::Box(Eigen::Isometry3d(Eigen::Translation3d(3, 3, 0)), Eigen::Vector3d(0.2, 6, 20))};
  scene.features = {
      {1, Eigen::AlignedBox3d(Eigen::Vector3d(-1, -0.5, -1.5), Eigen::Vector3d(1, 0.5, -0.5))}};
  const PointCloud pts = Lidar().Scan(scene, Pose());
  ASSERT_FALSE(pts.empty());
  for (const Eigen::Vector3f& p : pts) {
    EXPECT_GE(p.y(), 2.5f - 1e-5f);
    EXPECT_LE(p.y(), 3.5f + 1e-5f);
    EXPECT_GE(p.z(), -1.5f - 1e-5f);
    EXPECT_LE(p.z(), -0.5f + 1e-5f);
  }
  // Occlusion: the first hit counts. A featureless box in front of the feature wall hides it.
  SimScene hidden = scene;
  hidden.obstacles[0] = Obstacle::Box(Eigen::Isometry3d(Eigen::Translation3d(1.5, 0, 0)),
                                      Eigen::Vector3d(0.2, 20, 20));
  EXPECT_TRUE(Lidar().Scan(hidden, Pose()).empty());
}

TEST(LidarTest, SurfaceScansReturnEveryFirstHitFeaturesOrNot) {
  SimScene scene;  // the scene above: one featureless wall, one with a feature patch
  scene.obstacles = {
      Obstacle::Box(Eigen::Isometry3d(Eigen::Translation3d(3, -3, 0)), Eigen::Vector3d(0.2, 6, 20)),
      Obstacle::Box(Eigen::Isometry3d(Eigen::Translation3d(3, 3, 0)), Eigen::Vector3d(0.2, 6, 20))};
  scene.features = {
      {1, Eigen::AlignedBox3d(Eigen::Vector3d(-1, -0.5, -1.5), Eigen::Vector3d(1, 0.5, -0.5))}};
  const Lidar lidar;
  const PointCloud all = lidar.ScanSurfaces(scene, Pose());
  const PointCloud features = lidar.Scan(scene, Pose());
  EXPECT_GT(all.size(), 4 * features.size());
  EXPECT_LE(all.size(), std::size_t(lidar.rays()));
  bool left = false, right = false;
  for (const Eigen::Vector3f& p : all) {
    EXPECT_NEAR(p.x(), 2.9, 1e-4);  // both walls' near faces
    EXPECT_LE(p.cast<double>().norm(), 6.0 + 1e-6);
    left = left || p.y() < -0.5f;
    right = right || p.y() > 0.5f;
  }
  EXPECT_TRUE(left && right);
  // The same rays: a wall beyond the range returns nothing.
  SimScene far;
  far.obstacles = {Wall(6.5)};
  EXPECT_TRUE(lidar.ScanSurfaces(far, Pose()).empty());
}

TEST(LidarTest, FreeWaterSamplesStopShortOfTheHitAndRunToTheRangeOtherwise) {
  SimScene scene;
  scene.obstacles = {Wall(3.0)};  // near face at x = 2.9
  const Lidar lidar;
  const PointCloud free = lidar.ScanFree(scene, Pose(), 0.2, 2);
  ASSERT_FALSE(free.empty());
  for (const Eigen::Vector3f& p : free) {
    EXPECT_LT(p.x(), 2.9);  // in the water before the face (step / 2 short along its ray)
    EXPECT_LE(p.cast<double>().norm(), 6.0 - 0.1 + 1e-5);
  }
  // Stride 2: a quarter of the rays; each ray's samples from 0.1 m every 0.2 m.
  const PointCloud all_rays = lidar.ScanFree(scene, Pose(), 0.2, 1);
  EXPECT_NEAR(double(free.size()) / double(all_rays.size()), 0.25, 0.03);
  // Without the wall the rays run to their range: samples out to 6 - 0.1 m.
  const PointCloud open = lidar.ScanFree(SimScene(), Pose(), 0.2, 2);
  double open_far = 0;
  for (const Eigen::Vector3f& p : open) open_far = std::max(open_far, p.cast<double>().norm());
  EXPECT_GT(open_far, 5.7);
  EXPECT_LT(free.size(), open.size() * 9 / 10);  // the wall cut the rays ahead short
  // Every second row (38 of 75) and column (50 of 100): 1,900 rays of 29 or 30 samples.
  EXPECT_EQ(open.size() % 1900, 0u);
  EXPECT_GE(open.size() / 1900, 29u);
  EXPECT_LE(open.size() / 1900, 30u);
}

TEST(LidarTest, RayPrimitiveDistancesAreExact) {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(RayHit(Obstacle::Sphere({5, 0, 0}, 1), o, x), 4.0, 1e-12);
  EXPECT_LT(RayHit(Obstacle::Sphere({5, 3, 0}, 1), o, x), 0);
  const Obstacle cyl = Obstacle::Cylinder(Eigen::Isometry3d(Eigen::Translation3d(4, 0, 0)), 0.5, 2);
  EXPECT_NEAR(RayHit(cyl, o, x), 3.5, 1e-12);
  EXPECT_NEAR(RayHit(cyl, {4, 0, 5}, -Eigen::Vector3d::UnitZ()), 4.0, 1e-12);  // the top cap
  EXPECT_NEAR(RayHit(Wall(3.0), o, x), 2.9, 1e-12);
  EXPECT_LT(RayHit(Wall(3.0), o, -x), 0);
}

TEST(LidarTest, MeshesAreRayCastWithTheirFeatureRegions) {
  // A 2 x 2 m square of two triangles in the shape's y-z plane, placed 4 m ahead and turned 30
  // degrees about z: the ray along x meets it at 4 m, in either winding.
  Eigen::Isometry3d pose(Eigen::Translation3d(4, 0, 0));
  pose.rotate(Eigen::AngleAxisd(0.5235987755982988, Eigen::Vector3d::UnitZ()));
  const std::vector<Eigen::Vector3d> v = {{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}};
  const Obstacle mesh = Obstacle::Mesh(pose, v, {{0, 1, 2}, {0, 3, 2}});
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(RayHit(mesh, o, x), 4.0, 1e-12);
  EXPECT_LT(RayHit(mesh, o, -x), 0);           // behind the ray
  EXPECT_LT(RayHit(mesh, {0, 0, 1.5}, x), 0);  // above the square
  // Features only on the square's upper half (shape frame z > 0): a scan returns points there.
  SimScene scene;
  scene.obstacles = {mesh};
  scene.features = {
      {0, Eigen::AlignedBox3d(Eigen::Vector3d(-0.1, -1, 0), Eigen::Vector3d(0.1, 1, 1))}};
  LidarOptions level;
  level.mount = Eigen::Isometry3d::Identity();  // looking straight ahead
  const PointCloud pts = Lidar(level).Scan(scene, Pose());
  ASSERT_GT(pts.size(), 50u);
  for (const Eigen::Vector3f& p : pts) {
    const Eigen::Vector3d local = pose.inverse() * p.cast<double>();
    EXPECT_NEAR(local.x(), 0.0, 1e-6);
    EXPECT_GE(local.z(), -1e-9);
  }
}

}  // namespace
}  // namespace aquavis::sim

#include "aquavis/planner/motion_clearance.h"

#include <gtest/gtest.h>

#include <random>

#include "test_scenes.h"

namespace aquavis {
namespace {

const Eigen::Vector3d kBody(0.65, 0.45, 0.13);

// The bound holds: every body corner at every t lies within delta of the hull's chord point.
TEST(MotionClearanceTest, SweepBoundCoversEveryCornerOfTheSlerpMotion) {
  std::mt19937 rng(5);
  for (int k = 0; k < 200; ++k) {
    const Pose a = testing::RandomRobotPose(rng, 1.0), b = testing::RandomRobotPose(rng, 1.0);
    const double delta = RotationSweepBound(kBody, a, b);
    EXPECT_LE(delta, 0.5 * kBody.norm() + 1e-12);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner(c & 1 ? 0.325 : -0.325, c & 2 ? 0.225 : -0.225,
                                   c & 4 ? 0.065 : -0.065);
      for (int j = 0; j <= 20; ++j) {
        const double t = j / 20.0;
        const Eigen::Vector3d moving = InterpolateMotion(a, b, t).ToWorld(corner);
        const Eigen::Vector3d chord = (1 - t) * a.ToWorld(corner) + t * b.ToWorld(corner);
        EXPECT_LE((moving - chord).norm(), delta + 1e-9);
      }
    }
  }
  EXPECT_EQ(RotationSweepBound(kBody, Pose(), Pose::FromXyzRpy(3, 1, 0, 0, 0, 0)), 0.0);
}

// Against a wall the rotating body nearly touches mid-motion: the two-pose hull misses it, the
// motion clearance does not, and it equals the hull distance for a pure translation.
TEST(MotionClearanceTest, LowerBoundsTheDenselySampledMotion) {
  Scene s;
  Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();
  wall.translation() = Eigen::Vector3d(0, 0, 0.9);
  s.obstacles.push_back(Obstacle::Box(wall, {4, 4, 0.2}));
  const auto w = CollisionWorld::Create(s);
  ASSERT_TRUE(w.ok());
  const Pose a = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0),
             b = Pose::FromXyzRpy(0.2, 0, 0, M_PI / 2, 0, 0);
  double dense = 1e9;
  for (int j = 0; j <= 200; ++j) {
    dense =
        std::min(dense, w->BodyDistance(kBody, InterpolateMotion(a, b, j / 200.0)).min_distance());
  }
  const double hull = w->SweptDistance(kBody, a, b).min_distance();
  const double motion = MotionClearance(*w, kBody, a, b, 10.0);
  EXPECT_GT(hull, dense + 0.005);  // the hull alone is not conservative here (9 mm)
  EXPECT_LE(motion, dense + 1e-9);
  EXPECT_GT(motion, dense - 2 * kDefaultMotionTolerance - 1e-6);  // and tight
  const Pose c = Pose::FromXyzRpy(1, 0, 0, 0, 0, 0);
  EXPECT_NEAR(MotionClearance(*w, kBody, a, c, 10.0), w->SweptDistance(kBody, a, c).min_distance(),
              1e-12);
  EXPECT_EQ(MotionClearance(*w, kBody, a, c, 0.1), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace aquavis

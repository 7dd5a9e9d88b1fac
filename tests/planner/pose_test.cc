#include "aquavis/planner/pose.h"

#include <gtest/gtest.h>

namespace aquavis {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(PoseTest, FrameConventions) {
  // Yaw +90 deg: body x (forward) points along world +y.
  EXPECT_NEAR(
      (Pose::FromXyzRpy(0, 0, 0, 0, 0, kPi / 2).ToWorld({1, 0, 0}) - Eigen::Vector3d(0, 1, 0))
          .norm(),
      0, 1e-12);
  // Positive pitch points the nose down.
  EXPECT_LT(Pose::FromXyzRpy(0, 0, 0, 0, 0.3, 0).ToWorld({1, 0, 0}).z(), 0);
  // Roll +90 deg: body z (up) points along world -y, body y (left) up.
  const Pose r = Pose::FromXyzRpy(1, 2, 3, kPi / 2, 0, 0);
  EXPECT_NEAR((r.ToWorld({0, 0, 1}) - Eigen::Vector3d(1, 1, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR(r.Roll(), kPi / 2, 1e-12);
}

TEST(PoseTest, FacingAlongPointsTheBodyXAxisAndRolls) {
  const Eigen::Vector3d d(1, 2, -2);
  EXPECT_LT(((FacingAlong(d) * Eigen::Vector3d::UnitX()) - d.normalized()).norm(), 1e-12);
  const Pose p(Eigen::Vector3d::Zero(), FacingAlong(d, 0.7));
  EXPECT_NEAR(p.Roll(), 0.7, 1e-12);
  EXPECT_LT(((p.orientation * Eigen::Vector3d::UnitX()) - d.normalized()).norm(), 1e-12);
}

TEST(PoseTest, IsometryRoundTrip) {
  const Pose p = Pose::FromXyzRpy(1, -2, 0.5, 0.3, -0.7, 2.0);
  const Pose q = Pose::FromIsometry(p.ToIsometry());
  EXPECT_NEAR((p.position - q.position).norm(), 0, 1e-12);
  EXPECT_NEAR(p.orientation.angularDistance(q.orientation), 0, 1e-9);
  EXPECT_NEAR(p.Roll(), 0.3, 1e-12);
}

}  // namespace
}  // namespace aquavis

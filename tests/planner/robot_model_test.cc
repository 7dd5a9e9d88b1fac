#include "aquavis/planner/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace aquavis {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(RobotModelTest, Aqua2PresetMatchesThePaper) {
  const RobotModel r = RobotModel::Aqua2();
  EXPECT_TRUE(r.Validate().ok());
  EXPECT_EQ(r.body_size, Eigen::Vector3d(0.65, 0.45, 0.13));
  ASSERT_EQ(r.cameras.size(), 1u);
  EXPECT_NEAR(r.cameras[0].hfov, 120 * kPi / 180, 1e-12);
  EXPECT_NEAR(r.cameras[0].vfov, 90 * kPi / 180, 1e-12);
  EXPECT_EQ(r.cameras[0].max_range, 6.0);
  // Optical axis (camera x) tilted 40 degrees below body x.
  const Eigen::Vector3d axis = r.cameras[0].extrinsic.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(axis.z(), -std::sin(40 * kPi / 180), 1e-12);
  EXPECT_NEAR(axis.x(), std::cos(40 * kPi / 180), 1e-12);
  EXPECT_EQ(r.clearance, 0.6);
  EXPECT_EQ(r.d_vis, 1.0);
  EXPECT_EQ(r.speed, 0.4);
}

TEST(RobotModelTest, DualPresetHasADownwardCamera) {
  const RobotModel r = RobotModel::Aqua2DualCamera();
  EXPECT_TRUE(r.Validate().ok());
  ASSERT_EQ(r.cameras.size(), 2u);
  const Eigen::Vector3d axis = r.cameras[1].extrinsic.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(axis.z(), -1.0, 1e-12);
}

TEST(RobotModelTest, PresetsByName) {
  EXPECT_EQ(RobotPreset("aqua2")->name, "aqua2");
  EXPECT_EQ(RobotPreset("aqua2_dual")->cameras.size(), 2u);
  EXPECT_FALSE(RobotPreset("Aqua3").has_value());
  for (const std::string& n : RobotPresetNames()) EXPECT_TRUE(RobotPreset(n).has_value()) << n;
}

TEST(RobotModelTest, ValidationNamesFieldAndReason) {
  RobotModel r = RobotModel::Aqua2DualCamera();
  r.cameras[1].hfov = 4.2;
  EXPECT_EQ(r.Validate("robot.").message(), "robot.cameras[1].hfov: must be in (0, pi), got 4.2");
  r = RobotModel::Aqua2();
  r.cameras[0].vfov = 0;
  EXPECT_EQ(r.Validate("robot.").message(), "robot.cameras[0].vfov: must be in (0, pi), got 0");
  r = RobotModel::Aqua2();
  r.body_size.y() = -0.1;
  EXPECT_EQ(r.Validate().message(), "body_size.y: must be finite and > 0, got -0.1");
  r = RobotModel::Aqua2();
  r.cameras[0].max_range = 0.0;
  EXPECT_EQ(r.Validate().message(),
            "cameras[0].max_range: must be finite and > min_range (0), got 0");
  r = RobotModel::Aqua2();
  r.d_vis = std::nan("");
  EXPECT_EQ(r.Validate().message(), "d_vis: must be finite and > 0, got nan");
  r = RobotModel::Aqua2();
  r.clearance = -1;
  EXPECT_EQ(r.Validate().code(), StatusCode::kInvalidArgument);
  r = RobotModel::Aqua2();
  r.cameras[0].extrinsic.linear() *= 2.0;
  EXPECT_EQ(r.Validate().message(),
            "cameras[0].extrinsic: rotation must be orthonormal with determinant +1");
}

TEST(CameraTest, FrustumEdges) {
  Camera c;
  c.hfov = kPi / 2;
  c.vfov = kPi / 2;
  c.min_range = 0;
  c.max_range = 10;
  EXPECT_TRUE(c.SeesPointInCameraFrame({1, 0.99, 0}));
  EXPECT_FALSE(c.SeesPointInCameraFrame({1, 1.01, 0}));
  EXPECT_TRUE(c.SeesPointInCameraFrame({1, 0, -0.99}));
  EXPECT_FALSE(c.SeesPointInCameraFrame({1, 0, -1.01}));
  EXPECT_FALSE(c.SeesPointInCameraFrame({-1, 0, 0}));
  EXPECT_FALSE(c.SeesPointInCameraFrame({10.01, 0, 0}));
}

}  // namespace
}  // namespace aquavis

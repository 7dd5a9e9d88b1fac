#include "aquavis/sim/vehicle.h"

#include <gtest/gtest.h>

#include <cmath>

namespace aquavis::sim {
namespace {

TEST(VehicleTest, FollowsWaypointsToTheLastAtItsSpeed) {
  Vehicle v(Pose::FromXyzRpy(0, 0, 0, 0, 0, 0));
  std::vector<Waypoint> wps;
  for (int i = 1; i <= 10; ++i) wps.push_back({{1.0 * i, 0, 0}, 0});
  v.Follow(wps);
  double t = 0;
  while (!v.done() && t < 60) v.Step(0.05), t += 0.05;
  ASSERT_TRUE(v.done());
  EXPECT_LT((v.pose().position - Eigen::Vector3d(10, 0, 0)).norm(), 0.26);
  EXPECT_NEAR(t, 9.75 / 0.4, 0.5);  // 0.4 m/s; the last waypoint counts within 0.25 m
  EXPECT_NEAR(v.travelled(), v.pose().position.x(), 1e-9);
}

TEST(VehicleTest, TurnAndRollRatesAreBounded) {
  VehicleOptions o;
  o.max_turn_rate = 0.5;
  o.max_roll_rate = 0.4;
  Vehicle v(Pose::FromXyzRpy(0, 0, 0, 0, 0, 0), o);
  v.Follow({{{-5, 0.5, 0}, 1.2}});  // behind, with a roll to take
  const double dt = 0.02;
  Pose prev = v.pose();
  double max_turn = 0, max_roll_step = 0;
  for (int i = 0; i < 400; ++i) {
    v.Step(dt);
    const Eigen::Vector3d a = prev.orientation.toRotationMatrix().col(0);
    const Eigen::Vector3d b = v.pose().orientation.toRotationMatrix().col(0);
    max_turn = std::max(max_turn, std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
    max_roll_step = std::max(max_roll_step, std::abs(v.pose().Roll() - prev.Roll()));
    prev = v.pose();
  }
  EXPECT_LE(max_turn, o.max_turn_rate * dt + 1e-9);
  EXPECT_LE(max_roll_step, o.max_roll_rate * dt + 1e-6);
  EXPECT_NEAR(v.pose().Roll(), 1.2, 0.05);  // it got there
}

TEST(VehicleTest, ANewPlanReplacesTheOldOne) {
  Vehicle v(Pose::FromXyzRpy(0, 0, 0, 0, 0, 0));
  v.Follow({{{10, 0, 0}, 0}});
  for (int i = 0; i < 20; ++i) v.Step(0.05);
  v.Follow({{{0.4, 0, 0}, 0}, {{2, 2, 0}, 0}});  // the first is already reached: skipped
  for (int i = 0; i < 400 && !v.done(); ++i) v.Step(0.05);
  EXPECT_TRUE(v.done());
  EXPECT_LT((v.pose().position - Eigen::Vector3d(2, 2, 0)).norm(), 0.26);
}

}  // namespace
}  // namespace aquavis::sim

#include "aquavis/sim/vehicle.h"

#include <algorithm>
#include <cmath>

namespace aquavis::sim {

Vehicle::Vehicle(const Pose& start, VehicleOptions options) : options_(options), pose_(start) {}

void Vehicle::Follow(const std::vector<Waypoint>& waypoints) {
  waypoints_ = waypoints;
  next_ = 0;
  while (next_ < waypoints_.size() &&
         (waypoints_[next_].position - pose_.position).norm() < options_.reach_radius) {
    ++next_;
  }
}

void Vehicle::Step(double dt) {
  if (done()) return;
  const Waypoint& target = waypoints_[next_];
  const Eigen::Vector3d to = target.position - pose_.position;
  Eigen::Matrix3d r = pose_.orientation.toRotationMatrix();
  // Turn the body x axis towards the target by at most max_turn_rate * dt, about the axis that
  // rotates one onto the other (yaw and pitch together; no roll from this).
  const Eigen::Vector3d x = r.col(0), want = to.normalized();
  const double angle = std::acos(std::clamp(x.dot(want), -1.0, 1.0));
  if (angle > 1e-9) {
    Eigen::Vector3d axis = x.cross(want);
    if (axis.norm() < 1e-12) axis = r.col(2);  // straight behind: turn about the body z axis
    const double turn = std::min(angle, options_.max_turn_rate * dt);
    r = Eigen::AngleAxisd(turn, axis.normalized()).toRotationMatrix() * r;
  }
  // Roll about the (new) body x axis towards the waypoint's roll, bounded.
  const Pose oriented(pose_.position, Eigen::Quaterniond(r));
  double droll = target.roll - oriented.Roll();
  droll = std::atan2(std::sin(droll), std::cos(droll));
  const double roll = std::clamp(droll, -options_.max_roll_rate * dt, options_.max_roll_rate * dt);
  r = Eigen::AngleAxisd(roll, r.col(0)).toRotationMatrix() * r;
  pose_.orientation = Eigen::Quaterniond(r).normalized();
  // Slow down while the heading is off, as a waypoint follower does (no orbiting a waypoint
  // closer than the turning radius).
  const double cos_off = std::max(0.0, pose_.orientation.toRotationMatrix().col(0).dot(want));
  const double step = std::min(options_.speed * dt * cos_off * cos_off, to.norm());
  pose_.position += step * pose_.orientation.toRotationMatrix().col(0);
  travelled_ += step;
  if ((target.position - pose_.position).norm() < options_.reach_radius) ++next_;
}

}  // namespace aquavis::sim

#include "bridge_options.h"

#include <cmath>
#include <sstream>

namespace aquavis::ros_bridge {
namespace {

std::string Got(double v) {
  std::ostringstream os;
  os << ", got " << v;
  return os.str();
}

}  // namespace

std::string BridgeOptions::Validate() const {
  if (servers.empty()) return "~server: at least one host:port";
  for (const std::string& s : servers) {
    const std::size_t colon = s.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == s.size()) {
      return "~server: expected host:port[,host:port...], got '" + s + "'";
    }
  }
  if (!(deadline > 0) || !std::isfinite(deadline)) return "~deadline: must be > 0" + Got(deadline);
  if (frame_id.empty()) return "~frame_id: must not be empty";
  if (!(period > 0) || !std::isfinite(period)) return "~period: must be > 0" + Got(period);
  if (!(replan_distance > 0) || !std::isfinite(replan_distance)) {
    return "~replan_distance: must be > 0" + Got(replan_distance);
  }
  if (!(goal_tolerance >= 0) || !std::isfinite(goal_tolerance)) {
    return "~goal_tolerance: must be >= 0" + Got(goal_tolerance);
  }
  if (!(frustum_range > 0) || !std::isfinite(frustum_range)) {
    return "~frustum_range: must be > 0" + Got(frustum_range);
  }
  if (!(max_age > 0) || !std::isfinite(max_age)) return "~max_age: must be > 0" + Got(max_age);
  if (min_map_points < 0) return "~min_map_points: must be >= 0" + Got(min_map_points);
  if (!(diagnostics_period > 0) || !std::isfinite(diagnostics_period)) {
    return "~diagnostics_period: must be > 0" + Got(diagnostics_period);
  }
  if (!(tf_timeout >= 0) || !std::isfinite(tf_timeout)) {
    return "~tf_timeout: must be >= 0" + Got(tf_timeout);
  }
  if (time_budget && !(*time_budget < deadline)) {
    return "~time_budget: must be below ~deadline (" + std::to_string(deadline) +
           " s) so that a plan stopped by its budget still answers" + Got(*time_budget);
  }
  return "";
}

std::string BareFrame(const std::string& frame) {
  return frame.empty() || frame[0] != '/' ? frame : frame.substr(1);
}

bool SameFrame(const std::string& a, const std::string& b) { return BareFrame(a) == BareFrame(b); }

std::string Staleness(const std::string& topic, double now, double arrived, double max_age) {
  if (now - arrived <= max_age) return "";
  std::ostringstream os;
  os.precision(3);
  os << topic << ": stale, its last message arrived " << now - arrived << " s ago (~max_age "
     << max_age << " s); not planning from it";
  return os.str();
}

void ReplanClock::NewGoal(const Eigen::Vector3d& goal) {
  goal_ = goal;
  goal_new_ = true;
}

bool ReplanClock::Reached(const Eigen::Vector3d& position) const {
  return goal_ && (position - *goal_).norm() <= options_.goal_tolerance;
}

std::string ReplanClock::Due(double now, const Eigen::Vector3d& position) const {
  if (!goal_ || Reached(position)) return "";
  if (goal_new_) return "new goal";
  if (!last_time_ || now - *last_time_ >= options_.period) return "period";
  if ((position - last_position_).norm() >= options_.replan_distance) return "progress";
  return "";
}

void ReplanClock::Planned(double now, const Eigen::Vector3d& position) {
  goal_new_ = false;
  last_time_ = now;
  last_position_ = position;
}

}  // namespace aquavis::ros_bridge

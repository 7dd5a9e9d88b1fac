#include "aquavis/planner/trajectory_evaluator.h"

#include "aquavis/planner/field_checks.h"
#include "aquavis/planner/motion_clearance.h"

#include <algorithm>
#include <cmath>

namespace aquavis {

TrajectoryEvaluator::TrajectoryEvaluator(const RobotModel& robot, const CollisionWorld& world,
                                         const EvaluatorOptions& options)
    : robot_(robot), world_(&world), options_(options) {}

std::vector<int> TrajectoryEvaluator::VisibleObjectives(
    const Pose& state, const std::vector<ObjectivePoints>& objectives,
    std::vector<int>* points_seen) const {
  const VisibilityOptions vis = options_.visibility();
  std::vector<int> out;
  if (points_seen != nullptr) points_seen->clear();
  for (std::size_t v = 0; v < objectives.size(); ++v) {
    const int n = PointsSeen(*world_, robot_, state, objectives[v], vis);
    if (n == 0) continue;
    out.push_back(static_cast<int>(v));
    if (points_seen != nullptr) points_seen->push_back(n);
  }
  return out;
}

std::vector<int> TrajectoryEvaluator::VisibleObjectives(
    const Pose& state, const std::vector<Eigen::Vector3d>& objectives) const {
  return VisibleObjectives(state, ObjectivePoints::FromCentres(objectives));
}

StatusOr<TrajectoryMetrics> TrajectoryEvaluator::Evaluate(
    const Trajectory& traj, const std::vector<Eigen::Vector3d>& objectives) const {
  return Evaluate(traj, ObjectivePoints::FromCentres(objectives));
}

StatusOr<TrajectoryMetrics> TrajectoryEvaluator::Evaluate(
    const Trajectory& traj, const std::vector<ObjectivePoints>& objectives) const {
  const std::size_t n = traj.size();
  if (n < 2) {
    return Status::InvalidArgument("trajectory",
                                   "needs at least 2 states, got " + std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    AQUAVIS_RETURN_IF_ERROR(checks::CheckPose("trajectory[" + std::to_string(i) + "]", traj[i]));
  }
  for (std::size_t v = 0; v < objectives.size(); ++v) {
    const std::string field = "objectives[" + std::to_string(v) + "]";
    AQUAVIS_RETURN_IF_ERROR(checks::CheckPosition(field, objectives[v].centre));
    AQUAVIS_RETURN_IF_ERROR(CheckObjectivePoints(field + ".points", objectives[v].points,
                                                 field + ".normals", objectives[v].normals));
  }

  TrajectoryMetrics m;
  m.states.resize(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    m.path_length += (traj[i + 1].position - traj[i].position).norm();
  }
  const double av = m.path_length / double(n - 1);  // Eq. ave_length (8)

  double sum_obj = 0, sum_align = 0;
  for (std::size_t i = 0; i < n; ++i) {
    StateMetrics& s = m.states[i];
    s.clearance = world_->BodyDistance(robot_.body_size, traj[i]).min_distance();
    m.min_state_clearance = std::min(m.min_state_clearance, s.clearance);
    s.visible_objectives = VisibleObjectives(traj[i], objectives, &s.points_seen);
    if (!s.visible_objectives.empty()) ++m.states_seeing;

    // Eq. gen_vis (5) with the single projected point per camera of Eq. spec_vis (6).
    if (!objectives.empty() && !robot_.cameras.empty()) {
      double best = std::numeric_limits<double>::infinity();
      for (const Camera& cam : robot_.cameras) {
        const Eigen::Vector3d f =
            traj[i].ToIsometry() * (cam.extrinsic * Eigen::Vector3d(robot_.d_vis, 0, 0));
        for (const auto& v : objectives) best = std::min(best, (f - v.centre).norm());
      }
      s.d_obj = best;
      sum_obj += best;
    }
    // Eq. spec_align (7).
    if (i + 1 < n) {
      const Eigen::Vector3d ahead =
          traj[i].ToWorld(Eigen::Vector3d(av - options_.align_epsilon, 0, 0));
      s.d_align = (ahead - traj[i + 1].position).norm();
      sum_align += s.d_align;
    }
  }
  m.m = double(m.states_seeing) / double(n);
  if (!objectives.empty() && !robot_.cameras.empty()) m.mean_d_obj = sum_obj / double(n);
  m.mean_d_align = sum_align / double(n - 1);

  m.segment_clearance.resize(n - 1);
  const double required = robot_.clearance - options_.clearance_tolerance;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    // The follower's motion (position linear, orientation slerp), not only the two-pose hull.
    const double d = MotionClearance(*world_, robot_.body_size, traj[i], traj[i + 1],
                                     std::numeric_limits<double>::infinity());
    m.segment_clearance[i] = d;
    m.min_segment_clearance = std::min(m.min_segment_clearance, d);
    if (!(d >= required) && m.first_unsafe_segment < 0)
      m.first_unsafe_segment = static_cast<int>(i);
  }
  // The hull of a segment contains the body at both ends, so the segment check covers states.
  m.collision_free = m.first_unsafe_segment < 0 && m.min_state_clearance >= required;
  return m;
}

}  // namespace aquavis

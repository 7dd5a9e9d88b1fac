// Scores a trajectory (sequence of poses) against a robot, a scene and a set of objectives: the
// metrics every comparison in the paper is made with.
//
//   M       (Eq. eq_M_exec (1)) = |{ s_i : F_{s_i} ∩ V != ∅ }| / n, where an objective v is in F_s
//   when
//           some camera sees one of its points (visibility.h: in the frustum and, with
//           check_occlusion, the sight line free but for the world's sight tolerance).
//   d_obj(s)   (Eq. gen_vis (5) with Eq. spec_vis (6)) = min over cameras c and objectives v of
//              | T_w^s T_r^c [d_vis 0 0 1]^T - v |.
//   d_align(s_i) (Eq. spec_align (7), i = 1..n-1) = | T_w^{s_i} [av(S) - eps 0 0 1]^T - p_{i+1} |,
//              av(S) = path length / (n - 1) (Eq. ave_length (8)).
//   clearance: signed distance body-to-scene at every state, and for every segment a lower bound
//              on the clearance of the follower's continuous motion (position linear, orientation
//              slerp): the swept hull of Eq. HH_s (4), subdivided and reduced by the rotation sweep
//              bound where the orientation changes (motion_clearance.h). collision_free = min
//              segment clearance >= d_safe - tolerance.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/pose.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/planner/visibility.h"
#include "aquavis/status/status.h"

namespace aquavis {

struct EvaluatorOptions {
  bool check_occlusion = true;  ///< the sight line must be free (default on; visibility.h)
  /// Metres of the sight line at the objective's point not checked; negative (default): the
  /// world's sight_tolerance() (visibility.h).
  double sight_tolerance = -1;
  double align_epsilon = 0.05;       ///< the paper's small positive epsilon, metres
  double clearance_tolerance = 0.0;  ///< collision_free accepts d_safe - tolerance, metres, >= 0

  /// The visibility.h options these stand for (check_occlusion, sight_tolerance).
  VisibilityOptions visibility() const { return {check_occlusion, sight_tolerance}; }
};

struct StateMetrics {
  std::vector<int> visible_objectives;  ///< indices into the objective list, ascending
  std::vector<int> points_seen;         ///< per visible objective: how many of its points
  double clearance = std::numeric_limits<double>::infinity();  ///< body at this state, metres
  double d_obj = std::numeric_limits<double>::quiet_NaN();     ///< NaN without objectives/cameras
  double d_align = std::numeric_limits<double>::quiet_NaN();   ///< NaN for the last state
};

struct TrajectoryMetrics {
  double m = 0.0;  ///< fraction of states seeing >= 1 objective, in [0, 1]
  int states_seeing = 0;
  double path_length = 0.0;  ///< metres
  double min_state_clearance = std::numeric_limits<double>::infinity();
  /// Continuous motion between states (motion_clearance.h), metres.
  double min_segment_clearance = std::numeric_limits<double>::infinity();
  int first_unsafe_segment = -1;  ///< lowest segment index below d_safe - tolerance, or -1
  bool collision_free = true;
  double mean_d_obj = std::numeric_limits<double>::quiet_NaN();  ///< NaN without objectives
  double mean_d_align = std::numeric_limits<double>::quiet_NaN();
  std::vector<StateMetrics> states;
  std::vector<double> segment_clearance;  ///< size n - 1
};

class TrajectoryEvaluator {
 public:
  /// `robot` must be valid (RobotModel::Validate); `world` must outlive the evaluator.
  TrajectoryEvaluator(const RobotModel& robot, const CollisionWorld& world,
                      const EvaluatorOptions& options = {});

  /// Errors: fewer than 2 states, non-finite or non-unit orientations (field "trajectory[i]"),
  /// non-finite objectives ("objectives[i]").
  StatusOr<TrajectoryMetrics> Evaluate(const Trajectory& trajectory,
                                       const std::vector<ObjectivePoints>& objectives) const;
  /// Each centre its own one point (ObjectivePoints::FromCentres).
  StatusOr<TrajectoryMetrics> Evaluate(const Trajectory& trajectory,
                                       const std::vector<Eigen::Vector3d>& objectives) const;

  /// Objectives visible from one state (indices, ascending), as used for M; `points_seen`, when
  /// given, gets how many points of each.
  std::vector<int> VisibleObjectives(const Pose& state,
                                     const std::vector<ObjectivePoints>& objectives,
                                     std::vector<int>* points_seen = nullptr) const;
  std::vector<int> VisibleObjectives(const Pose& state,
                                     const std::vector<Eigen::Vector3d>& objectives) const;

 private:
  RobotModel robot_;
  const CollisionWorld* world_;
  EvaluatorOptions options_;
};

}  // namespace aquavis

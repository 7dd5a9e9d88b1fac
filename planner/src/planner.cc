#include "aquavis/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "aquavis/planner/builtin_scenes.h"
#include "aquavis/planner/collision_world.h"
#include "validation.h"

namespace aquavis {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// n states at equal arc length along a polyline; each faces the next state, the first keeps the
// start orientation.
Trajectory Resample(const std::vector<Eigen::Vector3d>& path, const Pose& start, int n) {
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    cum[i] = cum[i - 1] + (path[i] - path[i - 1]).norm();
  std::vector<Eigen::Vector3d> p(n);
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = cum.back() * double(k) / double(n - 1);
    while (seg + 2 < path.size() && cum[seg + 1] < s) ++seg;
    const double l = cum[seg + 1] - cum[seg];
    const double t = l > 1e-12 ? std::clamp((s - cum[seg]) / l, 0.0, 1.0) : 0.0;
    p[k] = path[seg] + t * (path[seg + 1] - path[seg]);
  }
  p.front() = path.front();
  p.back() = path.back();
  Trajectory traj(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d d = k + 1 < n ? p[k + 1] - p[k] : p[k] - p[k - 1];
    traj[k] = Pose(p[k], d.norm() > 1e-9 ? FacingAlong(d) : start.orientation);
  }
  traj.front() = start;
  return traj;
}

// A detour bulging by `amplitude` along `offset` (unit), sin-shaped.
Trajectory Detour(const Pose& start, const Eigen::Vector3d& goal, const Eigen::Vector3d& offset,
                  double amplitude, int n) {
  std::vector<Eigen::Vector3d> p(n);
  for (int k = 0; k < n; ++k) {
    const double s = double(k) / double(n - 1);
    p[k] = start.position + s * (goal - start.position) + amplitude * std::sin(M_PI * s) * offset;
  }
  return Resample(p, start, n);
}

double MaxRotationIncrement(const TrajectoryProblem& problem, const Eigen::VectorXd& x) {
  const int n = problem.states();
  const int first = 3 * (n - 2);
  return x.segment(first, 3 * (n - 1)).cwiseAbs().maxCoeff();
}

Status ValidatePose(const std::string& field, const Pose& p) {
  if (!p.position.allFinite()) {
    return Status::InvalidArgument(field + ".position", "coordinates must be finite");
  }
  const double qn = p.orientation.coeffs().norm();
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-6) {
    return Status::InvalidArgument(field + ".orientation",
                                   "must be a unit quaternion, got norm " + internal::Num(qn));
  }
  return Status::Ok();
}

}  // namespace

const char* ToString(PlanOutcome o) {
  switch (o) {
    case PlanOutcome::kConverged:
      return "CONVERGED";
    case PlanOutcome::kConvergedAfterRetry:
      return "CONVERGED_AFTER_RETRY";
    case PlanOutcome::kIterationLimitSafe:
      return "ITERATION_LIMIT_SAFE";
    case PlanOutcome::kTimeLimitSafe:
      return "TIME_LIMIT_SAFE";
    case PlanOutcome::kNoSafeTrajectory:
      return "NO_SAFE_TRAJECTORY";
    case PlanOutcome::kStartInCollision:
      return "START_IN_COLLISION";
    case PlanOutcome::kGoalInCollision:
      return "GOAL_IN_COLLISION";
    case PlanOutcome::kInvalidInput:
      return "INVALID_INPUT";
  }
  return "UNKNOWN";
}

bool IsSafe(PlanOutcome o) {
  return o == PlanOutcome::kConverged || o == PlanOutcome::kConvergedAfterRetry ||
         o == PlanOutcome::kIterationLimitSafe || o == PlanOutcome::kTimeLimitSafe;
}

Status PlannerOptions::Validate(const std::string& prefix) const {
  if (!(std::isfinite(time_budget) && time_budget > 0 && time_budget <= 3600)) {
    return Status::InvalidArgument(
        prefix + "time_budget", "must be in (0, 3600] seconds, got " + internal::Num(time_budget));
  }
  AQUAVIS_RETURN_IF_ERROR(internal::CheckPositive(prefix + "detour_amplitude", detour_amplitude));
  AQUAVIS_RETURN_IF_ERROR(
      internal::CheckNonNegative(prefix + "acceptance_tolerance", acceptance_tolerance));
  AQUAVIS_RETURN_IF_ERROR(internal::CheckPositive(prefix + "rrt.step", rrt.step));
  if (rrt.max_samples < 1 || rrt.max_samples > 1000000) {
    return Status::InvalidArgument(prefix + "rrt.max_samples", "must be in [1, 1000000], got " +
                                                                   std::to_string(rrt.max_samples));
  }
  return Status::Ok();
}

Status PlanRequest::Validate() const {
  for (const Status& s :
       {ValidatePose("start", start), robot.Validate("robot."), weights.Validate("weights."),
        optimizer.Validate("optimizer."), planner.Validate("planner."),
        memory_options.Validate("memory_options.")}) {
    if (!s.ok()) return s;
  }
  if (!goal.allFinite()) return Status::InvalidArgument("goal", "coordinates must be finite");
  if ((goal - start.position).norm() < 1e-3) {
    return Status::InvalidArgument("goal", "must differ from start.position (by >= 1 mm)");
  }
  if (!aquanav_mode && weights.v_w > 0 && robot.cameras.empty()) {
    return Status::InvalidArgument("robot.cameras", "v_w > 0 needs at least one camera");
  }
  AQUAVIS_RETURN_IF_ERROR(scene.Validate("scene."));
  if (!(extraction.prefilter_voxel >= 0 && std::isfinite(extraction.prefilter_voxel))) {
    return Status::InvalidArgument(
        "extraction.prefilter_voxel",
        "must be finite and >= 0, got " + internal::Num(extraction.prefilter_voxel));
  }
  if (!(extraction.dbscan.eps > 0 && std::isfinite(extraction.dbscan.eps))) {
    return Status::InvalidArgument(
        "extraction.eps", "must be finite and > 0, got " + internal::Num(extraction.dbscan.eps));
  }
  if (extraction.dbscan.min_points < 1) {
    return Status::InvalidArgument(
        "extraction.min_points",
        "must be >= 1, got " + std::to_string(extraction.dbscan.min_points));
  }
  for (std::size_t i = 0; i < user_objectives.size(); ++i) {
    if (!user_objectives[i].allFinite()) {
      return Status::InvalidArgument("user_objectives[" + std::to_string(i) + "]",
                                     "coordinates must be finite");
    }
  }
  return ObjectiveMemory::FromStored(memory, memory_options).status();
}

PlanResult Planner::Plan(const PlanRequest& req, const StopCondition& user_stop) {
  const Clock::time_point t0 = Clock::now();
  PlanResult out;
  auto invalid = [&](const Status& s) {
    out.outcome = PlanOutcome::kInvalidInput;
    out.status = s;
    out.reason = s.message();
    out.timings.total = Seconds(t0, Clock::now());
    return out;
  };
  // ---- validation: every field named ---------------------------------------------------------
  if (Status s = req.Validate(); !s.ok()) return invalid(s);
  CostWeights weights = req.weights;
  if (req.aquanav_mode) weights.v_w = 0.0;
  // The stop condition covers the preparation too: a deadline or cancel that comes while the
  // collision index is built or DBSCAN runs ends the plan right after that step.
  const StopCondition stop =
      user_stop ||
      StopCondition::Deadline(t0 + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(req.planner.time_budget)));
  auto stopped_early = [&](const char* stage) {
    out.stop = stop.Check();
    if (out.stop == StopReason::kNone) return false;
    out.outcome = PlanOutcome::kNoSafeTrajectory;
    out.reason = std::string("stopped (") + ToString(out.stop) + ") " + stage +
                 "; no trajectory was optimized";
    out.timings.total = Seconds(t0, Clock::now());
    return true;
  };
  StatusOr<CollisionWorld> world = CollisionWorld::Create(req.scene);
  if (!world.ok()) return invalid(world.status());
  if (stopped_early("after building the collision index")) return out;

  // ---- objectives ----------------------------------------------------------------------------
  StatusOr<ObjectiveMemory> memory = ObjectiveMemory::FromStored(req.memory, req.memory_options);
  if (!memory.ok()) return invalid(memory.status());
  StatusOr<ExtractionResult> extracted =
      ExtractObjectives(req.scene.feature_cloud, req.extraction, &*memory);
  if (!extracted.ok()) {
    return invalid(Status::InvalidArgument("extraction", extracted.status().message()));
  }
  StatusOr<std::vector<Eigen::Vector3d>> objectives =
      CombineObjectives(*memory, req.user_objectives);
  if (!objectives.ok()) return invalid(objectives.status());
  if (req.planner.objectives_ahead_only) {
    const Eigen::Vector3d ahead = req.goal - req.start.position;
    std::vector<Eigen::Vector3d> kept;
    for (const Eigen::Vector3d& v : *objectives) {
      const double t = (v - req.start.position).dot(ahead) / ahead.squaredNorm();
      const double off = (v - (req.start.position + t * ahead)).norm();
      if (t > 0 && t <= 1 && off <= ahead.norm()) kept.push_back(v);
    }
    *objectives = std::move(kept);
  }
  out.extraction = *extracted;
  out.memory = memory->stored();
  out.objectives = *objectives;
  const Clock::time_point t1 = Clock::now();
  out.timings.objectives = Seconds(t0, t1);
  if (stopped_early("after objective extraction")) return out;

  // ---- start and goal ------------------------------------------------------------------------
  const RobotModel& robot = req.robot;
  const int n = req.optimizer.states;
  auto too_close = [&](const Pose& p, const char* what, PlanOutcome outcome) -> bool {
    DistanceQuery q;
    q.reach = robot.clearance;
    const DistanceResult r = world->BodyDistance(robot.body_size, p, q);
    if (r.empty() || r.min_distance() >= robot.clearance) return false;
    std::ostringstream os;
    os.precision(3);
    os << what << " is " << r.min_distance() << " m from obstacle " << r.contacts[0].obstacle
       << " (" << ToString(world->obstacles()[r.contacts[0].obstacle].type)
       << "), less than the clearance " << robot.clearance << " m";
    out.outcome = outcome;
    out.reason = os.str();
    return true;
  };
  const Trajectory straight = [&] {
    Trajectory t = StraightLine(req.start, req.goal, n);
    t.front() = req.start;
    return t;
  }();
  if (too_close(req.start, "start", PlanOutcome::kStartInCollision) ||
      too_close(straight.back(), "goal", PlanOutcome::kGoalInCollision)) {
    out.timings.total = Seconds(t0, Clock::now());
    return out;
  }

  // ---- optimization over initializations -------------------------------------------------------
  TrajectoryProblem problem(robot, *world, *objectives, weights, req.optimizer, req.start,
                            req.goal);
  IpoptSolverOptions sopt;
  sopt.max_iterations = req.optimizer.max_iterations;
  sopt.tolerance = req.optimizer.tolerance;
  sopt.hessian = req.optimizer.hessian;
  sopt.stall_iterations = req.optimizer.stall_iterations;
  sopt.stall_improvement = req.optimizer.stall_improvement;
  sopt.stall_feasibility = req.optimizer.stall_feasibility;
  const double required = robot.clearance - req.planner.acceptance_tolerance;
  auto safe = [&](const Trajectory& t, double* min_clear) {
    DistanceQuery q;
    q.reach = robot.clearance;
    double lo = std::numeric_limits<double>::infinity();
    for (int k = 0; k + 1 < n; ++k) {
      const DistanceResult r = world->SweptDistance(robot.body_size, t[k], t[k + 1], q);
      lo = std::min(lo, r.empty() ? robot.clearance : r.min_distance());
    }
    *min_clear = lo;
    return lo >= required;
  };

  struct Candidate {
    Trajectory traj;
    double cost;
    std::string init;
  };
  std::optional<Candidate> accepted, fallback;
  int attempt_index = 0;
  // `last`: no initialization follows, so a stuck solve is not given up early.
  auto attempt = [&](const std::string& name, const Trajectory& init, bool last) {
    problem.SetReference(init);
    Eigen::VectorXd x = problem.ReferencePoint();
    AttemptReport rep;
    rep.initialization = name;
    SolveResult res;
    for (int outer = 0; outer < req.optimizer.outer_iterations; ++outer) {
      const Clock::time_point a = Clock::now();
      SolveResult pre;
      if (req.optimizer.hessian == HessianMode::kHybrid) {
        // Gauss-Newton steps first, then L-BFGS from where they got to.
        IpoptSolverOptions gn = sopt;
        gn.hessian = HessianMode::kGaussNewton;
        gn.max_iterations = req.optimizer.gauss_newton_iterations;
        // Leave Gauss-Newton for L-BFGS as soon as it stops gaining (it cycles near optima where
        // the visibility or clearance curvature it lacks matters).
        if (gn.stall_iterations > 0) gn.stall_iterations = std::min(gn.stall_iterations, 3);
        if (!last) gn.infeasible_stall_iterations = req.optimizer.infeasible_stall_iterations;
        gn.infeasible_stall_ratio = req.optimizer.infeasible_stall_ratio;
        pre = IpoptSolver::Solve(problem, x, gn, stop);
        rep.iterations += pre.iterations;
        if (pre.x.allFinite()) x = pre.x;
        sopt.hessian = HessianMode::kLimitedMemory;
      }
      IpoptSolverOptions lb = sopt;
      if (!last) lb.infeasible_stall_iterations = req.optimizer.infeasible_stall_iterations;
      lb.infeasible_stall_ratio = req.optimizer.infeasible_stall_ratio;
      if (pre.gave_up || pre.stop != StopReason::kNone) {
        res = pre;           // stuck (or stopped) already in the Gauss-Newton phase
        res.iterations = 0;  // counted above
      } else {
        lb.prior_violations = pre.violations;
        res = IpoptSolver::Solve(problem, x, lb, stop);
      }
      out.timings.optimization += Seconds(a, Clock::now());
      rep.iterations += res.iterations;
      const bool solved =
          res.status == SolveStatus::kConverged || res.status == SolveStatus::kAcceptable;
      if (!solved || outer + 1 == req.optimizer.outer_iterations ||
          MaxRotationIncrement(problem, res.x) < 0.3) {
        break;
      }
      // Re-anchor the orientations at the solution and polish from there.
      problem.SetReference(problem.ToTrajectory(res.x.data()));
      x = problem.ReferencePoint();
    }
    out.iterations += rep.iterations;
    const Clock::time_point e0 = Clock::now();
    const Trajectory traj = problem.ToTrajectory(res.x.data());
    rep.solve = res.status;
    rep.cost = res.cost;
    rep.safe = safe(traj, &rep.min_clearance);
    out.timings.evaluation += Seconds(e0, Clock::now());
    out.attempts.push_back(rep);
    const bool solved =
        res.status == SolveStatus::kConverged || res.status == SolveStatus::kAcceptable;
    if (rep.safe && solved) {
      accepted = Candidate{traj, res.cost, name};
    } else if (rep.safe && (!fallback || res.cost < fallback->cost)) {
      fallback = Candidate{traj, res.cost, name};
    }
    if (res.stop != StopReason::kNone) out.stop = res.stop;
    ++attempt_index;
  };

  attempt("straight", straight, !req.planner.sampling_warm_start && !req.planner.detours);
  // AquaNav's sampling-based correction, then detours, until one converges safely.
  std::vector<std::pair<std::string, Trajectory>> more;
  if (!accepted && req.planner.sampling_warm_start && !stop.ShouldStop()) {
    const Clock::time_point w0 = Clock::now();
    auto path = RrtConnect(*world, robot.body_size, robot.clearance, req.start.position, req.goal,
                           req.planner.rrt, req.planner.seed, stop);
    if (path) more.emplace_back("rrt_connect", Resample(*path, req.start, n));
    out.timings.warm_start += Seconds(w0, Clock::now());
  }
  if (req.planner.detours) {
    const Clock::time_point w0 = Clock::now();
    const Eigen::Vector3d dir = (req.goal - req.start.position).normalized();
    Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(dir);
    if (left.norm() < 1e-6) left = Eigen::Vector3d::UnitY();  // vertical travel
    left.normalize();
    const Eigen::Vector3d up = dir.cross(left).normalized();
    const double a = req.planner.detour_amplitude;
    more.emplace_back("detour_left", Detour(req.start, req.goal, left, a, n));
    more.emplace_back("detour_right", Detour(req.start, req.goal, -left, a, n));
    more.emplace_back("detour_up", Detour(req.start, req.goal, up, a, n));
    more.emplace_back("detour_down", Detour(req.start, req.goal, -up, a, n));
    out.timings.warm_start += Seconds(w0, Clock::now());
  }
  for (std::size_t i = 0; i < more.size(); ++i) {
    if (accepted || stop.ShouldStop()) break;
    attempt(more[i].first, more[i].second, i + 1 == more.size());
  }
  if (out.stop == StopReason::kNone) out.stop = stop.Check();

  // ---- result ----------------------------------------------------------------------------------
  const std::optional<Candidate>& chosen = accepted ? accepted : fallback;
  if (chosen) {
    const Clock::time_point e0 = Clock::now();
    EvaluatorOptions eo = req.planner.evaluator;
    eo.clearance_tolerance = req.planner.acceptance_tolerance;
    TrajectoryEvaluator evaluator(robot, *world, eo);
    StatusOr<TrajectoryMetrics> m = evaluator.Evaluate(chosen->traj, *objectives);
    out.timings.evaluation += Seconds(e0, Clock::now());
    if (m.ok() && m->collision_free) {
      out.metrics = *m;
      out.trajectory = chosen->traj;
      out.initialization = chosen->init;
      if (accepted) {
        out.outcome = chosen->init == "straight" ? PlanOutcome::kConverged
                                                 : PlanOutcome::kConvergedAfterRetry;
        out.reason = "converged from the " + chosen->init + " initialization";
      } else if (out.stop != StopReason::kNone) {
        out.outcome = PlanOutcome::kTimeLimitSafe;
        out.reason = std::string("stopped (") + ToString(out.stop) +
                     "); best safe trajectory so far, from " + chosen->init;
      } else {
        out.outcome = PlanOutcome::kIterationLimitSafe;
        out.reason = "no initialization converged; best safe iterate, from " + chosen->init;
      }
      double t = 0;
      out.timestamps.push_back(0);
      for (std::size_t i = 1; i < out.trajectory.size(); ++i) {
        t += (out.trajectory[i].position - out.trajectory[i - 1].position).norm() / robot.speed;
        out.timestamps.push_back(t);
      }
      for (const Pose& p : out.trajectory) out.waypoints.push_back({p.position, p.Roll()});
    }
  }
  if (!IsSafe(out.outcome) || out.trajectory.empty()) {
    out.outcome = PlanOutcome::kNoSafeTrajectory;
    std::ostringstream os;
    os << "no safe trajectory after " << out.attempts.size() << " initialization(s)";
    if (out.stop != StopReason::kNone) os << " (stopped: " << ToString(out.stop) << ")";
    out.reason = os.str();
    out.trajectory.clear();
  }
  out.timings.total = Seconds(t0, Clock::now());
  return out;
}

}  // namespace aquavis

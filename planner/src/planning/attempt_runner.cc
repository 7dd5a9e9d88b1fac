#include "planning/attempt_runner.h"

#include <algorithm>
#include <chrono>

namespace aquavis::internal {
namespace {
// Increments above this after a solve re-anchor the references (with outer_iterations > 1).
constexpr double kReanchorIncrement = 0.3;
// Gauss-Newton leaves for L-BFGS after this many non-improving iterations at most (it cycles near
// optima where the visibility or clearance curvature it lacks matters).
constexpr int kGaussNewtonStall = 3;

// The one mapping from the planner's options to the solver's.
IpoptSolverOptions BaseOptions(const OptimizerOptions& o, bool last) {
  IpoptSolverOptions s;
  s.max_iterations = o.max_iterations;
  s.tolerance = o.tolerance;
  s.hessian = o.hessian;
  s.stall = o.stall;
  if (last) {  // the last attempt is never given up
    s.stall.infeasible_iterations = 0;
    s.stall.infeasible_limit = 0;
  }
  return s;
}

// One outer iteration: Gauss-Newton then L-BFGS (hybrid), or a single solve.
SolveResult SolveOnce(const TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                      const OptimizerOptions& o, bool last, const StopCondition& stop,
                      int* iterations) {
  IpoptSolverOptions base = BaseOptions(o, last);
  if (o.hessian != HessianMode::kHybrid) {
    SolveResult r = IpoptSolver::Solve(problem, x0, base, stop);
    *iterations += r.iterations;
    return r;
  }
  IpoptSolverOptions gn = base;
  gn.hessian = HessianMode::kGaussNewton;
  gn.max_iterations = o.gauss_newton_iterations;
  if (gn.stall.iterations > 0)
    gn.stall.iterations = std::min(gn.stall.iterations, kGaussNewtonStall);
  SolveResult pre = IpoptSolver::Solve(problem, x0, gn, stop);
  *iterations += pre.iterations;
  if (pre.gave_up || pre.stop != StopReason::kNone) return pre;  // stuck or stopped already
  IpoptSolverOptions lb = base;
  lb.hessian = HessianMode::kLimitedMemory;
  lb.prior_violations = pre.violations;
  SolveResult r = IpoptSolver::Solve(problem, pre.x.allFinite() ? pre.x : x0, lb, stop);
  *iterations += r.iterations;
  return r;
}

}  // namespace

double MaxRotationIncrement(const TrajectoryProblem& problem, const Eigen::VectorXd& x) {
  const VariableLayout& v = problem.layout();
  return x.segment(v.rotations_begin(), v.rotations_size()).cwiseAbs().maxCoeff();
}

AttemptResult RunAttempt(TrajectoryProblem* problem, const Trajectory& initial,
                         const OptimizerOptions& options, bool last, const StopCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  AttemptResult out;
  problem->SetReference(initial);
  Eigen::VectorXd x = problem->ReferencePoint();
  for (int outer = 0; outer < options.outer_iterations; ++outer) {
    out.solve = SolveOnce(*problem, x, options, last, stop, &out.iterations);
    if (!out.solved() || outer + 1 == options.outer_iterations ||
        MaxRotationIncrement(*problem, out.solve.x) < kReanchorIncrement) {
      break;
    }
    // Re-anchor the orientations at the solution and polish from there.
    problem->SetReference(problem->ToTrajectory(out.solve.x.data()));
    x = problem->ReferencePoint();
  }
  out.trajectory = problem->ToTrajectory(out.solve.x.data());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace aquavis::internal

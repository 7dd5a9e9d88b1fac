// One optimization attempt from one initialization (internal to the planner): the hybrid Hessian
// sequencing (Gauss-Newton iterations, then L-BFGS from where they got to) and the optional
// re-anchoring of the orientation references between outer iterations (OptimizerOptions).
#pragma once

#include "aquavis/planner/ipopt_solver.h"
#include "aquavis/planner/optimizer_options.h"
#include "aquavis/planner/pose.h"
#include "aquavis/planner/stop_condition.h"
#include "aquavis/planner/trajectory_problem.h"

namespace aquavis::internal {

struct AttemptResult {
  SolveResult solve;      ///< the last solve (its status, stop, cost and final x)
  int iterations = 0;     ///< Ipopt iterations over every solve of the attempt
  double seconds = 0;     ///< wall time in Ipopt
  Trajectory trajectory;  ///< the poses of solve.x
  /// Converged or acceptable: the solver's own verdict (safety is judged by the caller).
  bool solved() const {
    return solve.status == SolveStatus::kConverged || solve.status == SolveStatus::kAcceptable;
  }
};

/// Solves `problem` from `initial` (n states, first the start). `last`: no initialization follows,
/// so a stuck solve is not given up early (the infeasible-stall test is off).
AttemptResult RunAttempt(TrajectoryProblem* problem, const Trajectory& initial,
                         const OptimizerOptions& options, bool last, const StopCondition& stop);

/// Largest |component| of the rotation increments at x (radians).
double MaxRotationIncrement(const TrajectoryProblem& problem, const Eigen::VectorXd& x);

}  // namespace aquavis::internal

// Solves a TrajectoryProblem with Ipopt (TNLP interface, limited-memory Hessian, MUMPS).
//
// Debian's Ipopt 3.11.9 with MUMPS crashes when two solves run at once in one process (MUMPS is not
// thread-safe), so Solve() holds a process-wide lock: solves in one process are serialized, and
// concurrency comes from several processes. The linear solver is fixed to MUMPS; no caller string
// ever reaches Ipopt's option parser.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "aquavis/planner/optimizer_options.h"
#include "aquavis/planner/stop_condition.h"
#include "aquavis/planner/trajectory_problem.h"

namespace aquavis {

enum class SolveStatus {
  kConverged,       ///< Ipopt's Solve_Succeeded
  kAcceptable,      ///< Solved_To_Acceptable_Level
  kIterationLimit,  ///< Maximum_Iterations_Exceeded
  kStopped,         ///< the stop condition fired (User_Requested_Stop)
  kInfeasible,      ///< Infeasible_Problem_Detected or restoration failure
  kFailed,          ///< any other Ipopt return (numerical trouble, invalid numbers, ...)
};
const char* ToString(SolveStatus status);

struct IpoptSolverOptions {
  int max_iterations = 300;  ///< >= 1
  double tolerance = 1e-3;   ///< Ipopt tol; acceptable_tol is 100x
  /// kGaussNewton or kLimitedMemory (the planner runs kHybrid as two solves).
  HessianMode hessian = HessianMode::kLimitedMemory;
  /// Run Ipopt's first-order derivative checker at the starting point instead of trusting the
  /// gradients; the report goes to `derivative_report_file`.
  bool derivative_test = false;
  /// The stall test of OptimizerOptions (stall_iterations 0: off). A stalled solve returns
  /// kAcceptable with ipopt_status "Stalled".
  int stall_iterations = 0;
  double stall_improvement = 5e-3;
  double stall_feasibility = 1e-3;
  /// OptimizerOptions::infeasible_stall_* (0: off). A solve given up this way returns
  /// kInfeasible with ipopt_status "Stalled_Infeasible".
  int infeasible_stall_iterations = 0;
  double infeasible_stall_ratio = 0.5;
  /// Violations of an earlier solve this one continues (SolveResult::violations), so that the
  /// infeasible-stall window spans both (the hybrid Hessian's two phases).
  std::vector<double> prior_violations;
  std::string derivative_report_file;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  std::string ipopt_status;  ///< Ipopt's ApplicationReturnStatus name
  StopReason stop = StopReason::kNone;
  int iterations = 0;
  double cost = 0.0;
  Eigen::VectorXd x;     ///< the final iterate (also after a stop or failure)
  bool gave_up = false;  ///< stopped by the infeasible-stall test (status kInfeasible)
  /// Constraint violation (max norm, metres) at each iteration, after prior_violations.
  std::vector<double> violations;
};

class IpoptSolver {
 public:
  static SolveResult Solve(const TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                           const IpoptSolverOptions& options, const StopCondition& stop);
};

}  // namespace aquavis

// Solves a TrajectoryProblem with Ipopt (TNLP interface, MUMPS; the Hessian is Ipopt's L-BFGS or
// the problem's Gauss-Newton blocks, HessianMode). The solver layer's options are
// IpoptSolverOptions; the planner maps its OptimizerOptions onto them in one place
// (attempt_runner.cc).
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
/// "converged", "acceptable", "iteration_limit", "stopped", "infeasible", "failed".
const char* ToString(SolveStatus status);

struct IpoptSolverOptions {
  int max_iterations = kDefaultMaxIterations;  ///< in [1, 100000]
  /// Ipopt tol, > 0; acceptable_tol is kAcceptableToleranceFactor times it.
  double tolerance = kDefaultTolerance;
  /// kGaussNewton or kLimitedMemory (the planner runs kHybrid as two solves).
  HessianMode hessian = HessianMode::kLimitedMemory;
  /// Run Ipopt's first-order derivative checker at the starting point instead of trusting the
  /// gradients; the report goes to `derivative_report_file`.
  bool derivative_test = false;
  /// The stall and give-up rules (StallOptions; off by default for a plain solve). A stalled
  /// solve returns kAcceptable with ipopt_status "Stalled"; one given up returns kInfeasible with
  /// ipopt_status "Stalled_Infeasible".
  StallOptions stall = StallOptions::Off();
  /// Violations of an earlier solve this one continues (SolveResult::violations), so that the
  /// infeasible-stall window spans both (the hybrid Hessian's two phases).
  std::vector<double> prior_violations;
  std::string derivative_report_file;

  /// Every range above (field names as in this struct).
  Status Validate() const;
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
  /// Options that fail Validate() are not solved: kFailed, ipopt_status "Invalid_Options: ...".
  static SolveResult Solve(const TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                           const IpoptSolverOptions& options, const StopCondition& stop);
};

}  // namespace aquavis

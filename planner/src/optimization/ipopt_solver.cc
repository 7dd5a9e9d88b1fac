#include "aquavis/planner/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "aquavis/planner/field_checks.h"

namespace aquavis {
namespace {

std::mutex& SolveMutex() {
  static std::mutex m;
  return m;
}

// The TNLP adapter: every callback forwards to the problem, which owns the math.
class Nlp : public Ipopt::TNLP {
 public:
  Nlp(const TrajectoryProblem& p, const Eigen::VectorXd& x0, const StopCondition& stop, bool hess,
      const IpoptSolverOptions& o)
      : p_(p), x0_(x0), stop_(stop), x_(x0), hess_(hess), o_(o), viol_(o.prior_violations) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = p_.num_variables();
    m = p_.num_constraints();
    nnz_jac = p_.jacobian_nonzeros();
    nnz_h = hess_ ? p_.hessian_nonzeros() : 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    p_.Bounds(xl, xu, gl, gu);
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Ipopt::Index j = 0; j < n; ++j) x[j] = x0_[j];
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = p_.Cost(x, nullptr);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    p_.Cost(x, g);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    p_.Constraints(x, g);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      p_.JacobianStructure(rows, cols);
    } else {
      p_.JacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!hess_) return false;
    if (values == nullptr) {
      p_.HessianStructure(rows, cols);
    } else {
      p_.HessianValues(x, obj_factor, lambda, values);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities* cq) override {
    iterations_ = iter;
    stop_reason_ = stop_.Check();
    if (stop_reason_ != StopReason::kNone) return false;
    if (cq == nullptr) return true;
    // The callback's inf_pr is the slack formulation's residual; the stall tests want the
    // original constraints' violation (metres of clearance).
    const double viol = cq->unscaled_curr_nlp_constraint_violation(Ipopt::NORM_MAX);
    return !Stalled(mode, iter, obj, viol) && !StuckInfeasible(viol);
  }
  // Violation above tolerance and not reduced by the ratio over the window (see StallOptions).
  bool StuckInfeasible(double viol) {
    const int w = o_.stall.infeasible_iterations;
    viol_.push_back(std::isfinite(viol) ? viol : 1e300);
    const int k = static_cast<int>(viol_.size());
    never_feasible_ = never_feasible_ && viol > o_.stall.feasibility;
    if (o_.stall.infeasible_limit > 0 && k >= o_.stall.infeasible_limit && never_feasible_ &&
        viol > o_.stall.infeasible_limit_violation) {
      stuck_ = true;  // never feasible in the limit (StallOptions::infeasible_limit)
      return true;
    }
    if (w <= 0) return false;
    if (k <= w || viol <= o_.stall.feasibility) return false;
    const double before = *std::min_element(viol_.begin(), viol_.end() - w);
    const double recent = *std::min_element(viol_.end() - w, viol_.end());
    // A solve that was feasible before and wanders now is trading clearance for cost (normal for
    // an interior-point method); only one that never got feasible and stopped gaining is stuck.
    stuck_ = before > o_.stall.feasibility && recent > o_.stall.infeasible_ratio * before;
    return stuck_;
  }
  bool stuck() const { return stuck_; }
  bool never_feasible_ = true;
  const std::vector<double>& violations() const { return viol_; }
  // The stall test (StallOptions): the best feasible cost has not improved by the
  // fraction over the window, and the current iterate is feasible and about as good.
  bool Stalled(Ipopt::AlgorithmMode mode, int iter, double obj, double inf_pr) {
    if (o_.stall.iterations <= 0 || mode != Ipopt::RegularMode) return false;
    if (!(inf_pr <= o_.stall.feasibility) || !std::isfinite(obj)) return false;
    const double scale = std::max(1.0, std::abs(best_));
    if (!have_best_ || obj < best_ - o_.stall.improvement * scale) {
      best_ = obj;
      best_iter_ = iter;
      have_best_ = true;
      return false;
    }
    best_ = std::min(best_, obj);
    stalled_ =
        iter - best_iter_ >= o_.stall.iterations && obj <= best_ + o_.stall.improvement * scale;
    return stalled_;
  }
  bool stalled() const { return stalled_; }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    cost_ = obj;
  }

  const Eigen::VectorXd& x() const { return x_; }
  double cost() const { return cost_; }
  int iterations() const { return iterations_; }
  StopReason stop_reason() const { return stop_reason_; }

 private:
  const TrajectoryProblem& p_;
  Eigen::VectorXd x0_;
  StopCondition stop_;
  Eigen::VectorXd x_;
  double cost_ = 0;
  int iterations_ = 0;
  StopReason stop_reason_ = StopReason::kNone;
  bool hess_;
  IpoptSolverOptions o_;
  double best_ = 0;
  int best_iter_ = 0;
  bool have_best_ = false;
  bool stalled_ = false;
  std::vector<double> viol_;
  bool stuck_ = false;
};

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Internal_Error";
  }
}

}  // namespace

Status IpoptSolverOptions::Validate() const {
  AQUAVIS_RETURN_IF_ERROR(checks::CheckIterationCount("max_iterations", max_iterations));
  AQUAVIS_RETURN_IF_ERROR(checks::CheckPositive("tolerance", tolerance));
  if (hessian == HessianMode::kHybrid) {
    return Status::InvalidArgument("hessian",
                                   "must be gauss_newton or limited_memory (the planner runs "
                                   "hybrid as two solves)");
  }
  return stall.Validate("stall.");
}

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kStopped:
      return "stopped";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

namespace {

// Every Ipopt option we set; nothing else reaches Ipopt (no ipopt.opt, no caller strings).
void Configure(const IpoptSolverOptions& options, bool gauss_newton, Ipopt::OptionsList& o) {
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetStringValue("linear_solver", "mumps");
  o.SetStringValue("hessian_approximation", gauss_newton ? "exact" : "limited-memory");
  // A fixed, small barrier parameter: every start is a nearby guess (straight line, warm start or
  // the Gauss-Newton phase's result), so the central path need not be followed from far away.
  // Measured against the adaptive strategy (quality-function oracle, which also costs extra
  // solves per iteration) on clutter seeds 1-30: median 105 -> 45 ms (docs/benchmarks.md).
  o.SetStringValue("mu_strategy", "monotone");
  o.SetNumericValue("mu_init", 3e-3);
  o.SetIntegerValue("max_iter", options.max_iterations);

  o.SetNumericValue("tol", options.tolerance);
  // L-BFGS on a problem whose collision terms are only piecewise smooth rarely reaches a tight
  // dual tolerance; stop as "acceptable" once the cost has moved by less than 0.1 % for two
  // iterations with the constraints satisfied (measured: 2.5x fewer iterations than 1e-5 over four
  // iterations, the same M; docs/benchmarks.md). Safety never depends on it: the planner checks.
  o.SetNumericValue("acceptable_tol", kAcceptableToleranceFactor * options.tolerance);
  o.SetNumericValue("acceptable_obj_change_tol", 1e-3);
  o.SetNumericValue("acceptable_constr_viol_tol", 1e-4);
  o.SetNumericValue("constr_viol_tol", 1e-4);
  o.SetIntegerValue("acceptable_iter", 2);
  if (options.derivative_test) {
    o.SetStringValue("derivative_test", "first-order");
    o.SetNumericValue("derivative_test_tol", 1e-4);
    o.SetNumericValue("point_perturbation_radius", 0.0);
    o.SetStringValue("output_file", options.derivative_report_file);
    o.SetIntegerValue("file_print_level", 4);
    o.SetIntegerValue("max_iter", 0);
  }
}

}  // namespace

SolveResult IpoptSolver::Solve(const TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                               const IpoptSolverOptions& options, const StopCondition& stop) {
  if (const Status valid = options.Validate(); !valid.ok()) {
    SolveResult r;
    r.ipopt_status = "Invalid_Options: " + valid.message();
    r.x = x0;
    return r;
  }
  std::lock_guard<std::mutex> lock(SolveMutex());
  const bool gauss_newton = options.hessian == HessianMode::kGaussNewton;
  Ipopt::SmartPtr<Nlp> nlp = new Nlp(problem, x0, stop, gauss_newton, options);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Configure(options, gauss_newton, *app->Options());
  SolveResult r;
  // An empty file name: never read an ipopt.opt from the working directory (it could select a
  // linear solver that kills the process, or change results between machines).
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    r.ipopt_status = "Initialize_Failed";
    r.x = x0;
    return r;
  }
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  r.ipopt_status = StatusName(s);
  r.iterations = nlp->iterations();
  r.x = nlp->x();
  r.cost = nlp->cost();
  r.stop = nlp->stop_reason();
  r.violations = nlp->violations();
  switch (s) {
    case Ipopt::Solve_Succeeded:
      r.status = SolveStatus::kConverged;
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      r.status = SolveStatus::kAcceptable;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      r.status = SolveStatus::kIterationLimit;
      break;
    case Ipopt::User_Requested_Stop:
      if (nlp->stalled()) {
        r.status = SolveStatus::kAcceptable;
        r.ipopt_status = "Stalled";
      } else if (nlp->stuck()) {
        r.status = SolveStatus::kInfeasible;
        r.ipopt_status = "Stalled_Infeasible";
        r.gave_up = true;
      } else {
        r.status = SolveStatus::kStopped;
      }
      break;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      r.status = SolveStatus::kInfeasible;
      break;
    default:
      r.status = SolveStatus::kFailed;
      break;
  }
  if (r.x.size() != x0.size()) r.x = x0;  // finalize_solution not reached
  return r;
}

}  // namespace aquavis

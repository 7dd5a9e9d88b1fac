// The solver layer alone (ipopt_solver.h): how Ipopt's returns and our stop rules become
// SolveStatus, and its options validated before any solve. On Pillars (the problem the planner
// builds first: the AquaNav costs from the straight line) and on a trap whose start cannot become
// feasible (the narrow passage's cup).
#include "aquavis/planner/ipopt_solver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <optional>

#include "aquavis/planner/warm_starts.h"
#include "aquavis/scenes/builtin_scenes.h"

namespace aquavis {
namespace {

struct Fixture {
  // Without objectives: the AquaNav costs; with them, the visibility cost too.
  explicit Fixture(const BuiltinScene& s, int states = 20,
                   std::vector<Eigen::Vector3d> objectives = {})
      : scene(s), world(std::move(CollisionWorld::Create(scene.scene)).value()) {
    OptimizerOptions o;
    o.states = states;
    CostWeights w;
    if (objectives.empty()) w.v_w = 0;
    problem.emplace(
        ProblemSpec{RobotModel::Aqua2(), std::move(objectives), w, o, scene.start, scene.goal},
        world);
    problem->SetReference(StraightWarmStart(scene.start, scene.goal, states));
  }
  SolveResult Solve(const IpoptSolverOptions& o, const StopCondition& stop = {}) {
    return IpoptSolver::Solve(*problem, problem->ReferencePoint(), o, stop);
  }
  BuiltinScene scene;
  CollisionWorld world;
  std::optional<TrajectoryProblem> problem;
};

TEST(IpoptSolverTest, AFeasibleProblemConverges) {
  Fixture f(PillarsScene());
  const SolveResult r = f.Solve({});
  EXPECT_TRUE(r.status == SolveStatus::kConverged || r.status == SolveStatus::kAcceptable)
      << r.ipopt_status;
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.stop, StopReason::kNone);
  EXPECT_EQ(r.x.size(), f.problem->num_variables());
  ASSERT_FALSE(r.violations.empty());
  EXPECT_LE(r.violations.back(), 1e-3);
}

TEST(IpoptSolverTest, TheIterationLimitIsReportedAsSuch) {
  Fixture f(NarrowPassageScene());
  IpoptSolverOptions o;
  o.max_iterations = 2;
  const SolveResult r = f.Solve(o);
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit) << r.ipopt_status;
  EXPECT_EQ(r.ipopt_status, "Maximum_Iterations_Exceeded");
  EXPECT_LE(r.iterations, 2);
}

TEST(IpoptSolverTest, AFiredStopConditionStopsTheSolveWithItsReason) {
  Fixture f(PillarsScene());
  std::atomic<bool> cancel{true};
  const SolveResult r = f.Solve({}, StopCondition::Flag(&cancel));
  EXPECT_EQ(r.status, SolveStatus::kStopped) << r.ipopt_status;
  EXPECT_EQ(r.stop, StopReason::kCancelled);
  EXPECT_EQ(r.x.size(), f.problem->num_variables());  // the iterate comes back anyway
}

TEST(IpoptSolverTest, AHopelessStartIsGivenUpByTheInfeasibleStallRule) {
  Fixture f(NarrowPassageScene());
  IpoptSolverOptions o;
  o.stall = StallOptions::Off();
  const SolveResult plain = f.Solve(o);
  o.stall.infeasible_iterations = 5;
  o.stall.infeasible_ratio = 0.9;
  const SolveResult stuck = f.Solve(o);
  EXPECT_EQ(stuck.status, SolveStatus::kInfeasible) << stuck.ipopt_status;
  EXPECT_EQ(stuck.ipopt_status, "Stalled_Infeasible");
  EXPECT_TRUE(stuck.gave_up);
  EXPECT_LT(stuck.iterations, plain.iterations);
}

TEST(IpoptSolverTest, TheStallRuleEndsACrawlAsAcceptable) {
  // AquaVis on Pillars: the feature patches on the pillars' faces, 1.2 m above the path.
  Fixture f(PillarsScene(), 30, {{3, 1.8, 1.2}, {6, 1.8, 1.2}, {9, 1.8, 1.2}});
  IpoptSolverOptions o;  // L-BFGS, the crawl the rule is for
  o.stall = StallOptions::Off();
  const SolveResult plain = f.Solve(o);
  o.stall.iterations = 2;
  o.stall.improvement = 0.5;  // anything less than halving the cost is a stall
  const SolveResult stalled = f.Solve(o);
  EXPECT_EQ(stalled.status, SolveStatus::kAcceptable) << stalled.ipopt_status;
  EXPECT_EQ(stalled.ipopt_status, "Stalled");
  EXPECT_LT(stalled.iterations, plain.iterations);
}

TEST(IpoptSolverTest, InvalidOptionsAreRefusedBeforeAnySolve) {
  Fixture f(PillarsScene());
  const auto refused = [&](IpoptSolverOptions o, const std::string& field) {
    const SolveResult r = f.Solve(o);
    EXPECT_EQ(r.status, SolveStatus::kFailed);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_NE(r.ipopt_status.find("Invalid_Options: " + field), std::string::npos)
        << r.ipopt_status;
  };
  IpoptSolverOptions o;
  o.max_iterations = 0;
  refused(o, "max_iterations");
  o = {};
  o.tolerance = -1;
  refused(o, "tolerance");
  o = {};
  o.hessian = HessianMode::kHybrid;
  refused(o, "hessian");
  o = {};
  o.stall.infeasible_ratio = 1.5;
  refused(o, "stall.infeasible_ratio");
}

TEST(IpoptSolverTest, EveryStatusHasAName) {
  EXPECT_STREQ(ToString(SolveStatus::kConverged), "converged");
  EXPECT_STREQ(ToString(SolveStatus::kAcceptable), "acceptable");
  EXPECT_STREQ(ToString(SolveStatus::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(ToString(SolveStatus::kStopped), "stopped");
  EXPECT_STREQ(ToString(SolveStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(ToString(SolveStatus::kFailed), "failed");
}

}  // namespace
}  // namespace aquavis

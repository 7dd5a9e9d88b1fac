// One optimization attempt (planner/src/planning/attempt_runner.h): the hybrid sequencing converges
// where each Hessian mode does, the trajectory is the solution's, and a stop ends it within
// iterations.
#include "planning/attempt_runner.h"

#include <gtest/gtest.h>

#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/warm_starts.h"
#include "aquavis/scenes/builtin_scenes.h"

namespace aquavis::internal {
namespace {

TEST(AttemptRunnerTest, EveryHessianModeSolvesOpenWaterFromTheStraightLine) {
  const BuiltinScene s = OpenWaterScene();
  const auto world = CollisionWorld::Create(s.scene);
  ASSERT_TRUE(world.ok());
  ObjectiveMemory memory;
  ASSERT_TRUE(ExtractObjectives(s.scene.feature_cloud, {}, &memory).ok());
  for (HessianMode h :
       {HessianMode::kHybrid, HessianMode::kLimitedMemory, HessianMode::kGaussNewton}) {
    SCOPED_TRACE(ToString(h));
    OptimizerOptions o;
    o.hessian = h;
    TrajectoryProblem problem(
        {RobotModel::Aqua2(), memory.Positions(), CostWeights{}, o, s.start, s.goal}, *world);
    const Trajectory init = StraightWarmStart(s.start, s.goal, o.states);
    const AttemptResult r = RunAttempt(&problem, init, o, true, {});
    EXPECT_TRUE(r.solved()) << ToString(r.solve.status);
    EXPECT_GT(r.iterations, 0);
    ASSERT_EQ(static_cast<int>(r.trajectory.size()), o.states);
    EXPECT_LT((r.trajectory.back().position - s.goal).norm(), 1e-12);
    // The trajectory is the solution's, and the objectives pull it off the straight line.
    problem.SetReference(r.trajectory);
    EXPECT_NEAR(problem.Cost(problem.ReferencePoint().data(), nullptr), r.solve.cost,
                1e-6 * (1 + std::abs(r.solve.cost)));
    EXPECT_GT(MaxRotationIncrement(problem, r.solve.x), 0.0);
  }
}

TEST(AttemptRunnerTest, AStopConditionThatHoldsEndsTheAttemptAtOnce) {
  const BuiltinScene s = PillarsScene();
  const auto world = CollisionWorld::Create(s.scene);
  ASSERT_TRUE(world.ok());
  OptimizerOptions o;
  TrajectoryProblem problem({RobotModel::Aqua2(), {}, CostWeights{}, o, s.start, s.goal}, *world);
  const AttemptResult r = RunAttempt(&problem, StraightWarmStart(s.start, s.goal, o.states), o,
                                     true, StopCondition::Predicate([] { return true; }));
  EXPECT_EQ(r.solve.stop, StopReason::kCancelled);
  EXPECT_LE(r.iterations, 1);
  EXPECT_EQ(static_cast<int>(r.trajectory.size()), o.states);
}

}  // namespace
}  // namespace aquavis::internal

#include "aquavis/planner/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "aquavis/planner/motion_clearance.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/scenes/hard_scenes.h"

namespace aquavis {
namespace {

// Test outcomes must not depend on the machine's speed (sanitizers make it 3-5x slower): the
// budget is generous and the solver's iteration limits bound the work. Time limits have their own
// tests below; planning times are benchmarks (docs/benchmarks.md).
PlanRequest RequestFor(const BuiltinScene& s, bool aquanav = false) {
  PlanRequest r;
  r.start = s.start;
  r.goal = s.goal;
  r.scene = s.scene;
  r.aquanav_mode = aquanav;
  r.planner.time_budget = 120;
  return r;
}

// The safety contract, checked independently of the planner: a reported-safe trajectory passes
// the evaluator's continuous clearance check at d_safe - 1 cm, clears d_safe - 5 mm along the
// follower's motion sampled densely (position linear, orientation slerp, 16 samples a segment)
// against the scene's obstacles, starts at the start and ends at the goal; anything else carries
// no trajectory.
void ExpectHonest(const PlanRequest& req, const PlanResult& res) {
  if (!IsSafe(res.outcome)) {
    EXPECT_TRUE(res.trajectory.empty()) << ToString(res.outcome);
    return;
  }
  ASSERT_EQ(static_cast<int>(res.trajectory.size()), req.optimizer.states);
  auto world = CollisionWorld::Create(req.scene);
  ASSERT_TRUE(world.ok());
  EvaluatorOptions eo;
  eo.clearance_tolerance = 0.01;
  TrajectoryEvaluator e(req.robot, *world, eo);
  auto m = e.Evaluate(res.trajectory, res.objectives);
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->collision_free) << "min swept clearance " << m->min_segment_clearance;
  EXPECT_GE(m->min_segment_clearance, req.robot.clearance - 0.01);
  double dense = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < res.trajectory.size(); ++k) {
    for (int j = 0; j <= 16; ++j) {
      const Pose p = InterpolateMotion(res.trajectory[k], res.trajectory[k + 1], j / 16.0);
      dense = std::min(dense, world->BodyDistance(req.robot.body_size, p).min_distance());
    }
  }
  EXPECT_GE(dense, req.robot.clearance - 0.005);
  EXPECT_LT((res.trajectory.front().position - req.start.position).norm(), 1e-12);
  EXPECT_LT((res.trajectory.back().position - req.goal).norm(), 1e-12);
  ASSERT_EQ(res.timestamps.size(), res.trajectory.size());
  ASSERT_EQ(res.waypoints.size(), res.trajectory.size());
  const double expected_end = m->path_length / req.robot.speed;
  EXPECT_NEAR(res.timestamps.back(), expected_end, 1e-9);
}

TEST(PlannerTest, EveryBuiltinSceneIsSafeInBothModes) {
  const std::vector<std::string> hard = HardSceneNames();  // hard_scenes_test covers these
  for (const std::string& name : BuiltinSceneNames()) {
    if (std::find(hard.begin(), hard.end(), name) != hard.end()) continue;
    for (bool nav : {false, true}) {
      const PlanRequest req = RequestFor(*MakeBuiltinScene(name), nav);
      const PlanResult res = Planner::Plan(req);
      SCOPED_TRACE(name + (nav ? " aquanav" : " aquavis") + ": " + ToString(res.outcome) + ", " +
                   res.reason);
      EXPECT_TRUE(IsSafe(res.outcome));
      ExpectHonest(req, res);
    }
  }
}

// The paper's unsquared alignment term (Eq. spec_align (7)) plans as safely, and still sees.
TEST(PlannerTest, ThePapersUnsquaredAlignmentPlansSafely) {
  PlanRequest req = RequestFor(PillarsScene());
  req.optimizer.alignment = AlignmentForm::kNorm;
  const PlanResult res = Planner::Plan(req);
  ASSERT_TRUE(IsSafe(res.outcome)) << res.reason;
  ExpectHonest(req, res);
  EXPECT_GT(res.metrics.m, 0.5);
}

// The paper's claim: AquaVis observes objectives at markedly more states than AquaNav.
TEST(PlannerTest, AquaVisSeesMoreThanAquaNavOnPillarsAndShipwreck) {
  for (const char* name : {"pillars", "shipwreck"}) {
    const PlanResult vis = Planner::Plan(RequestFor(*MakeBuiltinScene(name), false));
    const PlanResult nav = Planner::Plan(RequestFor(*MakeBuiltinScene(name), true));
    ASSERT_TRUE(IsSafe(vis.outcome)) << name << ": " << vis.reason;
    ASSERT_TRUE(IsSafe(nav.outcome)) << name << ": " << nav.reason;
    std::printf("%s: M aquavis %.3f, aquanav %.3f\n", name, vis.metrics.m, nav.metrics.m);
    EXPECT_GE(vis.metrics.m, nav.metrics.m + 0.3) << name;
  }
}

// The 90-degree roll of the paper's Pillars run: rolling brings the down-tilted camera to bear on
// the feature patches above the path.
TEST(PlannerTest, PillarsAquaVisRollsTowardsThePillars) {
  const PlanResult vis = Planner::Plan(RequestFor(PillarsScene()));
  ASSERT_TRUE(IsSafe(vis.outcome));
  double max_roll = 0;
  std::string profile;
  for (const Waypoint& w : vis.waypoints) {
    max_roll = std::max(max_roll, std::abs(w.roll));
    profile += std::to_string(int(std::lround(w.roll * 180 / M_PI))) + " ";
  }
  std::printf("pillars roll profile (deg): %s\n", profile.c_str());
  EXPECT_GT(max_roll, 60 * M_PI / 180) << profile;
  const PlanResult nav = Planner::Plan(RequestFor(PillarsScene(), true));
  for (const Waypoint& w : nav.waypoints) EXPECT_LT(std::abs(w.roll), 5 * M_PI / 180);
}

class ClutterTest : public ::testing::TestWithParam<int> {};

// 30 seeds in three shards of ten (CI's time; the 50-seed figure, at least 95 % solved safely, is
// plan_bench's in docs/benchmarks.md): at most one failure per shard of ten; every failure comes
// back with the right outcome and no trajectory.
TEST_P(ClutterTest, SolvedSafelyOrHonestlyRefused) {
  int solved = 0;
  for (int k = 0; k < 10; ++k) {
    const std::uint64_t seed = 10 * GetParam() + k + 1;
    const PlanRequest req = RequestFor(ClutterScene(seed));
    const PlanResult res = Planner::Plan(req);
    SCOPED_TRACE("clutter seed " + std::to_string(seed) + ": " + ToString(res.outcome) + ", " +
                 res.reason);
    ExpectHonest(req, res);
    solved += IsSafe(res.outcome);
    if (!IsSafe(res.outcome)) {
      EXPECT_TRUE(res.outcome == PlanOutcome::kNoSafeTrajectory ||
                  res.outcome == PlanOutcome::kStartInCollision ||
                  res.outcome == PlanOutcome::kGoalInCollision);
    }
  }
  EXPECT_GE(solved, 9) << "shard " << GetParam();
}
INSTANTIATE_TEST_SUITE_P(Seeds, ClutterTest, ::testing::Range(0, 3));

// The narrow passage (a cup in front of a wall whose only window is 4.5 m off the line) is solved
// safely in both modes, whichever initialization it takes.
TEST(PlannerTest, NarrowPassageIsSolvedSafely) {
  for (bool nav : {false, true}) {
    const PlanRequest req = RequestFor(NarrowPassageScene(), nav);
    const PlanResult res = Planner::Plan(req);
    SCOPED_TRACE(std::string(nav ? "aquanav: " : "aquavis: ") + ToString(res.outcome) + ", " +
                 res.reason);
    ASSERT_TRUE(IsSafe(res.outcome));
    ExpectHonest(req, res);
    // The path goes through the window, not around the 24 m wall.
    double max_y = 0;
    for (const Pose& p : res.trajectory) max_y = std::max(max_y, p.position.y());
    EXPECT_GT(max_y, 3.2);
    EXPECT_LT(max_y, 7.0);
  }
}

// Where the straight line does not converge to a safe trajectory, the warm starts answer: clutter
// seed 21, whose straight-line solve fails, converges from RRT-Connect's path.
TEST(PlannerTest, WarmStartAnswersWhenTheStraightLineFails) {
  PlanRequest req = RequestFor(ClutterScene(19));
  req.planner.sample_first_when_blocked = false;  // the straight line first, as it fails
  const PlanResult res = Planner::Plan(req);
  ASSERT_EQ(res.outcome, PlanOutcome::kConvergedAfterRetry) << res.reason;
  ASSERT_GE(res.attempts.size(), 2u);
  EXPECT_EQ(res.attempts[0].initialization, "straight");
  EXPECT_EQ(res.initialization, "rrt_connect");
  ExpectHonest(req, res);
  // And with every warm start switched off, the same request has no safe answer.
  PlanRequest bare = req;
  bare.planner.sampling_warm_start = false;
  bare.planner.detours = false;
  const PlanResult none = Planner::Plan(bare);
  EXPECT_FALSE(none.outcome == PlanOutcome::kConverged ||
               none.outcome == PlanOutcome::kConvergedAfterRetry)
      << ToString(none.outcome);
  ExpectHonest(bare, none);
  // With more initializations to come, the stuck straight-line solve was given up early; as the
  // only attempt it ran on (StallOptions::infeasible_*).
  ASSERT_EQ(none.attempts.size(), 1u);
  EXPECT_EQ(res.attempts[0].solve, SolveStatus::kInfeasible);
  EXPECT_LE(res.attempts[0].iterations,
            req.optimizer.gauss_newton_iterations + req.optimizer.stall.infeasible_iterations + 1);
  EXPECT_GT(none.attempts[0].iterations, 2 * res.attempts[0].iterations);
}

// Clutter 19's straight line runs through a box: the sampled start is tried first and answers
// in fewer iterations than the straight line first; a free straight line (Pillars) still goes
// first.
TEST(PlannerTest, ABlockedStraightLineTriesTheSampledStartFirst) {
  const PlanRequest req = RequestFor(ClutterScene(19));
  const PlanResult res = Planner::Plan(req);
  ASSERT_TRUE(IsSafe(res.outcome)) << res.reason;
  ASSERT_FALSE(res.attempts.empty());
  EXPECT_EQ(res.attempts[0].initialization, "rrt_connect");
  EXPECT_EQ(res.initialization, "rrt_connect");
  ExpectHonest(req, res);
  PlanRequest straight_first = req;
  straight_first.planner.sample_first_when_blocked = false;
  const PlanResult old = Planner::Plan(straight_first);
  ASSERT_TRUE(IsSafe(old.outcome)) << old.reason;
  EXPECT_EQ(old.attempts[0].initialization, "straight");
  EXPECT_LT(res.iterations, old.iterations);
  const PlanResult free = Planner::Plan(RequestFor(PillarsScene()));
  ASSERT_FALSE(free.attempts.empty());
  EXPECT_EQ(free.attempts[0].initialization, "straight");
  EXPECT_EQ(free.outcome, PlanOutcome::kConverged);
}

// Table I's v_w row: more visibility weight, closer to the objectives, longer trajectory.
TEST(PlannerTest, RaisingVisibilityWeightLowersDObjAndLengthensTheTrajectory) {
  std::vector<double> d_obj, length;
  for (double v_w : {0.0, 0.3, 3.0}) {
    PlanRequest req = RequestFor(PillarsScene());
    req.weights.v_w = v_w;
    const PlanResult res = Planner::Plan(req);
    ASSERT_TRUE(IsSafe(res.outcome)) << v_w << ": " << res.reason;
    d_obj.push_back(res.metrics.mean_d_obj);
    length.push_back(res.metrics.path_length);
    std::printf("v_w %.1f: mean d_obj %.3f m, length %.3f m\n", v_w, d_obj.back(), length.back());
  }
  for (std::size_t i = 1; i < d_obj.size(); ++i) {
    EXPECT_LT(d_obj[i], d_obj[i - 1]);
    EXPECT_GT(length[i], length[i - 1]);
  }
}

TEST(PlannerTest, SameRequestSameTrajectoryBitForBit) {
  const PlanRequest req = RequestFor(ClutterScene(7));
  const PlanResult a = Planner::Plan(req), b = Planner::Plan(req);
  ASSERT_EQ(a.outcome, b.outcome);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(std::memcmp(a.trajectory[i].position.data(), b.trajectory[i].position.data(),
                          3 * sizeof(double)),
              0);
    EXPECT_EQ(std::memcmp(a.trajectory[i].orientation.coeffs().data(),
                          b.trajectory[i].orientation.coeffs().data(), 4 * sizeof(double)),
              0);
  }
  EXPECT_EQ(a.iterations, b.iterations);
}

// The stall test ends the L-BFGS crawl early: fewer iterations over a set of clutter scenes, every
// answer still safe, nearly the same cost each.
TEST(PlannerTest, StallTestSavesIterationsAndKeepsTheAnswerSafe) {
  int with = 0, without = 0;
  for (const char* name : {"clutter:6", "clutter:8", "shipwreck"}) {
    SCOPED_TRACE(name);
    const BuiltinScene s = *MakeBuiltinScene(name);
    PlanRequest on = RequestFor(s);
    PlanRequest off = on;
    off.optimizer.stall.iterations = 0;
    const PlanResult a = Planner::Plan(on);
    const PlanResult b = Planner::Plan(off);
    ExpectHonest(on, a);
    ExpectHonest(off, b);
    if (!IsSafe(a.outcome) || !IsSafe(b.outcome)) continue;
    with += a.iterations;
    without += b.iterations;
    EXPECT_LT(a.attempts.back().cost, 1.05 * b.attempts.back().cost + 1e-9);
  }
  EXPECT_LT(with, without);
}

TEST(PlannerTest, PenaltyFormIsSafeToo) {
  PlanRequest req = RequestFor(PillarsScene());
  req.optimizer.collision = CollisionForm::kPenalty;
  const PlanResult res = Planner::Plan(req);
  EXPECT_TRUE(IsSafe(res.outcome)) << res.reason;
  ExpectHonest(req, res);
}

// A plan that takes seconds: the narrow passage in AquaNav mode (the straight line fails, so
// warm starts follow) with 400 states.
PlanRequest SlowRequest() {
  PlanRequest req = RequestFor(NarrowPassageScene(), true);
  req.optimizer.states = 400;
  return req;
}

TEST(PlannerTest, SlowRequestIsSlow) {
  // Guards the two tests below: unstopped, the slow request runs well past their stop times.
  PlanRequest req = SlowRequest();
  req.planner.time_budget = 0.5;
  const PlanResult res = Planner::Plan(req);
  EXPECT_EQ(res.stop, StopReason::kDeadline) << ToString(res.outcome);
}

TEST(PlannerTest, CancelStopsPromptlyAndNeverReportsUnsafe) {
  std::atomic<bool> cancel{false};
  PlanRequest req = SlowRequest();
  req.planner.time_budget = 60;
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult res = Planner::Plan(req, StopCondition::Flag(&cancel));
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.join();
  EXPECT_EQ(res.stop, StopReason::kCancelled);
  EXPECT_TRUE(res.outcome == PlanOutcome::kTimeLimitSafe ||
              res.outcome == PlanOutcome::kNoSafeTrajectory)
      << ToString(res.outcome);
  EXPECT_LT(elapsed, 5.0);  // generous under sanitizers; the stop is polled every iteration
  ExpectHonest(req, res);
}

// A stop that comes during the preparation (collision index, DBSCAN) ends the plan right after
// that step, before any optimization.
TEST(PlannerTest, AStopDuringPreparationEndsThePlanBeforeOptimizing) {
  std::atomic<bool> cancel{true};
  const PlanRequest req = RequestFor(PillarsScene());
  const PlanResult res = Planner::Plan(req, StopCondition::Flag(&cancel));
  EXPECT_EQ(res.outcome, PlanOutcome::kNoSafeTrajectory);
  EXPECT_EQ(res.stop, StopReason::kCancelled);
  EXPECT_TRUE(res.trajectory.empty());
  EXPECT_TRUE(res.attempts.empty());
  EXPECT_EQ(res.reason,
            "stopped (cancelled) while building the collision index; no trajectory was optimized");
}

TEST(PlannerTest, TimeBudgetIsHonoured) {
  PlanRequest req = SlowRequest();
  req.planner.time_budget = 0.05;
  const PlanResult res = Planner::Plan(req);
  EXPECT_EQ(res.stop, StopReason::kDeadline);
  EXPECT_TRUE(res.outcome == PlanOutcome::kTimeLimitSafe ||
              res.outcome == PlanOutcome::kNoSafeTrajectory);
  ExpectHonest(req, res);
}

TEST(PlannerTest, StartAndGoalInCollision) {
  PlanRequest req = RequestFor(PillarsScene());
  req.start = Pose::FromXyzRpy(3, 1.6, 0, 0, 0, 0);  // 0.2 m from the first pillar's surface
  PlanResult res = Planner::Plan(req);
  EXPECT_EQ(res.outcome, PlanOutcome::kStartInCollision);
  EXPECT_NE(res.reason.find("start is"), std::string::npos) << res.reason;
  EXPECT_NE(res.reason.find("cylinder"), std::string::npos) << res.reason;
  req = RequestFor(PillarsScene());
  req.goal = Eigen::Vector3d(6, 2.2, 0);  // inside the second pillar
  res = Planner::Plan(req);
  EXPECT_EQ(res.outcome, PlanOutcome::kGoalInCollision);
  EXPECT_TRUE(res.trajectory.empty());
}

TEST(PlannerTest, InvalidInputNamesTheField) {
  struct Case {
    std::function<void(PlanRequest&)> mutate;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](PlanRequest& r) { r.start.position.x() = NAN; },
       "start.position: coordinates must be finite"},
      {[](PlanRequest& r) { r.goal = r.start.position; },
       "goal: must differ from start.position (by >= 1 mm)"},
      {[](PlanRequest& r) { r.goal.z() = INFINITY; }, "goal: coordinates must be finite"},
      {[](PlanRequest& r) { r.robot.cameras[0].hfov = 4.2; },
       "robot.cameras[0].hfov: must be in (0, pi), got 4.2"},
      {[](PlanRequest& r) { r.robot.cameras.clear(); },
       "robot.cameras: v_w > 0 needs at least one camera"},
      {[](PlanRequest& r) { r.weights.v_w = -1; }, "weights.v_w: must be finite and >= 0, got -1"},
      {[](PlanRequest& r) { r.optimizer.states = 2; },
       "optimizer.states: must be in [3, 500], got 2"},
      {[](PlanRequest& r) { r.planner.time_budget = 0; },
       "planner.time_budget: must be in (0, 3600] seconds, got 0"},
      {[](PlanRequest& r) { r.scene.voxel_size = -0.1; },
       "scene.voxel_size: must be in (0, 100000] m, got -0.1"},
      {[](PlanRequest& r) {
         r.user_objectives = {{Eigen::Vector3d(0, NAN, 0), {}, {}}};
       },
       "user_objectives[0]: coordinates must be finite"},
      {[](PlanRequest& r) { r.extraction.dbscan.min_points = 0; },
       "extraction.min_points: must be >= 1, got 0"},
      {[](PlanRequest& r) { r.optimizer.collision_band = 0; },
       "optimizer.collision_band: must be > 0, got 0"},
      {[](PlanRequest& r) { r.optimizer.collision_band = NAN; },
       "optimizer.collision_band: must be > 0, got nan"},
      {[](PlanRequest& r) { r.optimizer.stall.iterations = -1; },
       "optimizer.stall.iterations: must be in [0, 100000], got -1"},
      {[](PlanRequest& r) { r.optimizer.stall.improvement = 1; },
       "optimizer.stall.improvement: must be in (0, 1), got 1"},
      {[](PlanRequest& r) { r.optimizer.stall.infeasible_iterations = 100001; },
       "optimizer.stall.infeasible_iterations: must be in [0, 100000], got 100001"},
      {[](PlanRequest& r) { r.optimizer.stall.infeasible_ratio = 0; },
       "optimizer.stall.infeasible_ratio: must be in (0, 1), got 0"},
  };
  for (const Case& c : cases) {
    PlanRequest req = RequestFor(PillarsScene());
    c.mutate(req);
    const PlanResult res = Planner::Plan(req);
    EXPECT_EQ(res.outcome, PlanOutcome::kInvalidInput) << c.message;
    EXPECT_EQ(res.status.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(res.status.message(), c.message);
    EXPECT_TRUE(res.trajectory.empty());
  }
  // AquaNav mode needs no camera.
  PlanRequest nav = RequestFor(PillarsScene(), true);
  nav.robot.cameras.clear();
  EXPECT_TRUE(IsSafe(Planner::Plan(nav).outcome));
}

TEST(PlannerTest, ObjectiveMemoryComesBackUpdated) {
  PlanRequest req = RequestFor(PillarsScene());
  req.memory_options.capacity = 2;
  EXPECT_EQ(Planner::Plan(req).memory.size(), 2u);  // three patches, capacity two
  req.memory_options.capacity = 15;
  const PlanResult first = Planner::Plan(req);
  ASSERT_EQ(first.memory.size(), 3u);
  EXPECT_EQ(first.extraction.memory_report.added, 3);
  req.memory = first.memory;  // the stateless service: memory goes out and comes back
  const PlanResult again = Planner::Plan(req);
  EXPECT_EQ(again.memory.size(), 3u);
  EXPECT_EQ(again.extraction.memory_report.merged, 3);  // the same patches seen again
  // A remembered objective the current frame no longer shows still steers the plan.
  req.scene.feature_cloud.clear();
  const PlanResult blind = Planner::Plan(req);
  EXPECT_EQ(blind.objectives.size(), 3u);
  EXPECT_GE(blind.metrics.m, 0.5);
}

TEST(PlannerTest, AheadOnlyLeavesPassedObjectivesToTheMemory) {
  // Replanning from beside the second pillar: the first two pillars' objectives are behind.
  PlanRequest req = RequestFor(PillarsScene());
  req.start = Pose::FromXyzRpy(6.5, 0, 0, 0, 0, 0);
  req.goal = Eigen::Vector3d(10.5, 0, 0);
  const PlanResult all = Planner::Plan(req);
  ASSERT_EQ(all.objectives.size(), 3u);
  req.planner.objectives_ahead_only = true;
  const PlanResult ahead = Planner::Plan(req);
  ASSERT_TRUE(IsSafe(ahead.outcome)) << ahead.reason;
  EXPECT_EQ(ahead.memory.size(), 3u);      // remembered, all of them
  ASSERT_EQ(ahead.objectives.size(), 1u);  // planned against: the third pillar's only
  EXPECT_GT(ahead.objectives[0].x(), 8.0);
  // A goal short of the third pillar: its objective is beyond the goal and left out too.
  req.goal = Eigen::Vector3d(8.4, 0, 0);
  const PlanResult short_of = Planner::Plan(req);
  ASSERT_TRUE(IsSafe(short_of.outcome)) << short_of.reason;
  EXPECT_TRUE(short_of.objectives.empty());
  EXPECT_EQ(short_of.memory.size(), 3u);
  // Approaching a goal from the side: the third pillar lies within the half-space ahead but far
  // off the short straight path, so it does not pull the vehicle away from the goal.
  req.start = Pose::FromXyzRpy(4.7, 1.1, 1.1, 0, 0, 0);
  req.goal = Eigen::Vector3d(5, 0, 0);
  const PlanResult sideways = Planner::Plan(req);
  ASSERT_TRUE(IsSafe(sideways.outcome)) << sideways.reason;
  EXPECT_TRUE(sideways.objectives.empty());
}

TEST(PlannerTest, OutcomeNames) {
  EXPECT_STREQ(ToString(PlanOutcome::kConvergedAfterRetry), "converged_after_retry");
  EXPECT_STREQ(ToString(PlanOutcome::kNoSafeTrajectory), "no_safe_trajectory");
  EXPECT_TRUE(IsSafe(PlanOutcome::kTimeLimitSafe));
  EXPECT_FALSE(IsSafe(PlanOutcome::kGoalInCollision));
}

// The warm-up a worker runs before its first request is a real plan that converges.
TEST(PlannerTest, WarmUpPlansAndConverges) {
  EXPECT_EQ(Planner::WarmUp(), PlanOutcome::kConverged);
}

}  // namespace
}  // namespace aquavis

namespace aquavis {
namespace {

// A wall (0.2 m thick, 6 m long, 4 m tall) 2 m beside a 12 m line, and a rich patch field on its
// far face: never visible from the path. With the occlusion-aware visibility cost the AquaVis
// refinement is not pulled towards it and answers the AquaNav path (no length traded); the
// occlusion-blind cost bends the path towards the hidden patches. Neither sees them.
TEST(PlannerTest, APatchFieldBehindAWallIsNeitherSeenNorPaidFor) {
  BuiltinScene b;
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(12, 0, 0);
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(6, 2.1, 0);
  b.scene.obstacles.push_back(Obstacle::Box(at, Eigen::Vector3d(6, 0.2, 4)));
  for (double x = 4; x <= 8 + 1e-9; x += 0.5) {  // 9 patches, 0.3 m square, 5 cm samples
    for (double dx = -0.15; dx <= 0.15 + 1e-9; dx += 0.05) {
      for (double dz = -0.15; dz <= 0.15 + 1e-9; dz += 0.05) {
        b.scene.feature_cloud.emplace_back(float(x + dx), 2.201f, float(0.5 + dz));
      }
    }
  }
  PlanRequest nav = RequestFor(b, true);
  const PlanResult baseline = Planner::Plan(nav);
  ASSERT_TRUE(IsSafe(baseline.outcome)) << baseline.reason;
  PlanRequest aware = RequestFor(b);
  const PlanResult a = Planner::Plan(aware);
  ASSERT_TRUE(IsSafe(a.outcome)) << a.reason;
  ExpectHonest(aware, a);
  PlanRequest blind = aware;
  blind.planner.occlusion_aware_visibility = false;
  const PlanResult o = Planner::Plan(blind);
  ASSERT_TRUE(IsSafe(o.outcome)) << o.reason;
  ASSERT_GE(a.objectives.size(), 1u);
  EXPECT_EQ(a.metrics.m, 0.0);
  EXPECT_EQ(o.metrics.m, 0.0);
  EXPECT_LE(a.metrics.path_length, baseline.metrics.path_length + 0.01);
  EXPECT_GE(a.metrics.min_segment_clearance, baseline.metrics.min_segment_clearance - 0.01);
  // The blind refinement bends the path towards the hidden patches and pays length for nothing
  // (measured: 12.41 m against 12.00).
  EXPECT_GT(o.metrics.path_length, a.metrics.path_length + 0.1);
}

// A user objective given by its points: a pillar's centre lies inside the pillar, so by its centre
// alone no camera ever sees it; with points on the pillar's face (and their normals) the same
// objective is seen, and bad points are refused with their field.
TEST(PlannerTest, AUserObjectivesPointsAreWhatItIsSeenBy) {
  BuiltinScene b;
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(10, 0, 0);
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(5, 2.5, 0);
  b.scene.obstacles.push_back(Obstacle::Cylinder(at, 0.5, 3.0));
  PlanRequest centre = RequestFor(b, true);
  centre.user_objectives = {{Eigen::Vector3d(5, 2.5, 0), {}, {}}};
  const PlanResult c = Planner::Plan(centre);
  ASSERT_TRUE(IsSafe(c.outcome)) << c.reason;
  EXPECT_EQ(c.metrics.m, 0.0);
  PlanRequest points = centre;
  ObjectivePoints& u = points.user_objectives[0];
  for (double a = -0.6; a <= 0.6 + 1e-9; a += 0.3) {  // on the face towards the route
    const Eigen::Vector3d n(std::sin(a), -std::cos(a), 0);
    u.points.push_back(Eigen::Vector3d(5, 2.5, 0) + 0.505 * n);
    u.normals.push_back(n);
  }
  const PlanResult p = Planner::Plan(points);
  ASSERT_TRUE(IsSafe(p.outcome)) << p.reason;
  EXPECT_GT(p.metrics.m, 0.3);
  ASSERT_EQ(p.objective_points.size(), 1u);
  EXPECT_EQ(p.objective_points[0].points.size(), 5u);
  EXPECT_EQ(p.objective_points[0].normals.size(), 5u);
  u.normals[2] *= 2;
  EXPECT_EQ(Planner::Plan(points).reason,
            "user_objectives[0].normals[2]: must be a unit vector or zero (no normal), got length "
            "2");
}

// Validate once, by type: a checked request is planned without a second check of its fields or
// a second scan of its clouds (the collision index and the extraction take them as checked); an
// unchecked one is checked exactly once; a bad one never reaches the planner's stages.
TEST(PlannerTest, ARequestIsValidatedOncePerPlan) {
  const PlanRequest req = RequestFor(PillarsScene());
  const std::uint64_t checks = ValidatedPlanRequest::ChecksMade();
  const std::uint64_t scans = ValidatedScene::ScansMade();
  const StatusOr<ValidatedPlanRequest> valid = ValidatedPlanRequest::Check(req);
  ASSERT_TRUE(valid.ok()) << valid.status().message();
  EXPECT_EQ(ValidatedPlanRequest::ChecksMade(), checks + 1);
  EXPECT_EQ(ValidatedScene::ScansMade(), scans + 1);
  const PlanResult a = Planner::Plan(*valid);
  ASSERT_TRUE(IsSafe(a.outcome)) << a.reason;
  EXPECT_EQ(ValidatedPlanRequest::ChecksMade(), checks + 1)
      << "the checked request was checked again";
  EXPECT_EQ(ValidatedScene::ScansMade(), scans + 1) << "its scene was scanned again";
  const PlanResult b = Planner::Plan(req);
  EXPECT_EQ(ValidatedPlanRequest::ChecksMade(), checks + 2);
  EXPECT_EQ(ValidatedScene::ScansMade(), scans + 2);
  EXPECT_EQ(b.trajectory.size(), a.trajectory.size());
  EXPECT_EQ(b.metrics.path_length, a.metrics.path_length);  // the same plan either way
  PlanRequest bad = req;
  bad.optimizer.states = 2;
  EXPECT_EQ(ValidatedPlanRequest::Check(bad).status().message(),
            "optimizer.states: must be in [3, 500], got 2");
  EXPECT_EQ(ValidatedPlanRequest::Check(bad, RequestFieldNames::ProtoNames()).status().message(),
            "options.states: must be in [3, 500], got 2");
  EXPECT_EQ(Planner::Plan(bad).outcome, PlanOutcome::kInvalidInput);
}

}  // namespace
}  // namespace aquavis

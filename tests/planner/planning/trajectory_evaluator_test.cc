#include "aquavis/planner/trajectory_evaluator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace aquavis {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// One untilted camera at the body origin: 90 x 60 degrees, range [0.5, 5].
RobotModel SimpleRobot() {
  RobotModel r;
  r.body_size = V(0.65, 0.45, 0.13);
  Camera c;
  c.hfov = kPi / 2;
  c.vfov = kPi / 3;
  c.min_range = 0.5;
  c.max_range = 5.0;
  r.cameras = {c};
  r.clearance = 0.6;
  r.d_vis = 1.0;
  return r;
}

CollisionWorld World(const Scene& s) { return std::move(CollisionWorld::Create(s)).value(); }

Trajectory Line(const std::vector<V>& pts) {
  Trajectory t;
  for (const V& p : pts) t.push_back(Pose(p, Eigen::Quaterniond::Identity()));
  return t;
}

TEST(TrajectoryEvaluatorTest, VisibilityFollowsFrustumAndRange) {
  const CollisionWorld w = World(Scene{});
  EvaluatorOptions opt;
  opt.check_occlusion = false;
  TrajectoryEvaluator e(SimpleRobot(), w, opt);
  const Pose p;
  const std::vector<V> obj = {V(2, 0, 0),    // ahead: visible
                              V(2, 1.9, 0),  // azimuth 43.5 deg < 45: visible
                              V(2, 2.1, 0),  // azimuth 46.4 deg: outside
                              V(2, 0, 1.1),  // elevation 28.8 deg < 30: visible
                              V(2, 0, 1.2),  // elevation 31.0 deg: outside
                              V(5.5, 0, 0),  // beyond max range
                              V(0.4, 0, 0),  // closer than min range
                              V(-2, 0, 0)};  // behind
  EXPECT_EQ(e.VisibleObjectives(p, obj), (std::vector<int>{0, 1, 3}));
  // Yawing 90 degrees left brings (0,2,0) into view and (2,0,0) out of it.
  EXPECT_EQ(e.VisibleObjectives(Pose::FromXyzRpy(0, 0, 0, 0, 0, kPi / 2), {V(2, 0, 0), V(0, 2, 0)}),
            (std::vector<int>{1}));
}

TEST(TrajectoryEvaluatorTest, MIsTheFractionOfStatesSeeingSomething) {
  const CollisionWorld w = World(Scene{});
  TrajectoryEvaluator e(SimpleRobot(), w);
  // Objective at x = 3: states at x = 0, 1, 2 see it (ranges 3, 2, 1); x = 2.8 is too close
  // (0.2 < 0.5), x = 4 has it behind.
  auto m = e.Evaluate(Line({V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(2.8, 0, 0), V(4, 0, 0)}),
                      {V(3, 0, 0)});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->states_seeing, 3);
  EXPECT_DOUBLE_EQ(m->m, 3.0 / 5.0);
  EXPECT_TRUE(m->states[3].visible_objectives.empty());
  // No objectives at all: M = 0, d_obj undefined.
  auto none = e.Evaluate(Line({V(0, 0, 0), V(1, 0, 0)}), std::vector<Eigen::Vector3d>{});
  EXPECT_EQ(none->m, 0.0);
  EXPECT_TRUE(std::isnan(none->mean_d_obj));
}

TEST(TrajectoryEvaluatorTest, SecondCameraSeesWhatTheFirstCannot) {
  const CollisionWorld w = World(Scene{});
  EvaluatorOptions opt;
  opt.check_occlusion = false;
  const RobotModel dual = RobotModel::Aqua2DualCamera();
  TrajectoryEvaluator both(dual, w, opt);
  RobotModel front_only = dual;
  front_only.cameras.resize(1);
  TrajectoryEvaluator front(front_only, w, opt);
  const std::vector<V> below = {V(0, 0, -2)};  // straight down: only the downward camera
  EXPECT_TRUE(front.VisibleObjectives(Pose(), below).empty());
  EXPECT_EQ(both.VisibleObjectives(Pose(), below), (std::vector<int>{0}));
}

TEST(TrajectoryEvaluatorTest, OccludedObjectivesAreNotVisibleByDefault) {
  Scene s;
  Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();
  wall.translation() = V(2, 0, 0);
  s.obstacles.push_back(Obstacle::Box(wall, V(0.1, 2, 2)));
  const CollisionWorld w = World(s);
  const std::vector<V> obj = {V(4, 0, 0), V(4, 2.5, 0)};  // behind the wall / beside it
  TrajectoryEvaluator occl(SimpleRobot(), w);
  EXPECT_EQ(occl.VisibleObjectives(Pose(), {V(4, 0, 0), V(3, 2.5, 0)}), (std::vector<int>{1}));
  EvaluatorOptions off;
  off.check_occlusion = false;
  TrajectoryEvaluator no_occl(SimpleRobot(), w, off);
  EXPECT_EQ(no_occl.VisibleObjectives(Pose(), {V(4, 0, 0), V(3, 2.5, 0)}),
            (std::vector<int>{0, 1}));
  // An objective on the wall's near face is not occluded by the wall itself.
  EXPECT_EQ(occl.VisibleObjectives(Pose(), {V(1.95, 0.3, 0)}), (std::vector<int>{0}));
  (void)obj;
}

TEST(TrajectoryEvaluatorTest, PathLength) {
  const CollisionWorld w = World(Scene{});
  TrajectoryEvaluator e(SimpleRobot(), w);
  auto m = e.Evaluate(Line({V(0, 0, 0), V(3, 4, 0), V(3, 4, 2)}), std::vector<Eigen::Vector3d>{});
  EXPECT_DOUBLE_EQ(m->path_length, 7.0);
}

TEST(TrajectoryEvaluatorTest, StateAndSweptClearanceAndSafetyFlag) {
  Scene s;
  s.obstacles.push_back(Obstacle::Sphere(V(0, 1, 0), 0.5));
  const CollisionWorld w = World(s);
  TrajectoryEvaluator e(SimpleRobot(), w);
  auto m = e.Evaluate(Line({V(-2, 0, 0), V(2, 0, 0)}), std::vector<Eigen::Vector3d>{});
  ASSERT_TRUE(m.ok());
  // States: nearest body point (+-1.675, 0.225, 0) to the centre (0,1,0), minus the radius.
  const double state = std::hypot(1.675, 0.775) - 0.5;
  EXPECT_NEAR(m->min_state_clearance, state, 1e-6);
  EXPECT_NEAR(m->states[0].clearance, state, 1e-6);
  // Segment: the swept box's side face at y = 0.225 passes 0.775 from the centre.
  EXPECT_NEAR(m->min_segment_clearance, 0.275, 1e-6);
  EXPECT_FALSE(m->collision_free);  // 0.275 < 0.6 although both states have 1.35 m
  EXPECT_EQ(m->first_unsafe_segment, 0);
  // Further out the same segment is safe.
  auto far = e.Evaluate(Line({V(-2, -0.5, 0), V(2, -0.5, 0)}), std::vector<Eigen::Vector3d>{});
  EXPECT_NEAR(far->min_segment_clearance, 0.775, 1e-6);
  EXPECT_TRUE(far->collision_free);
  // A clearance tolerance accepts a near miss.
  EvaluatorOptions tol;
  tol.clearance_tolerance = 0.35;
  EXPECT_TRUE(TrajectoryEvaluator(SimpleRobot(), w, tol)
                  .Evaluate(Line({V(-2, 0, 0), V(2, 0, 0)}), std::vector<Eigen::Vector3d>{})
                  ->collision_free);
}

TEST(TrajectoryEvaluatorTest, DObjIsDistanceFromProjectedPointToNearestObjective) {
  const CollisionWorld w = World(Scene{});
  RobotModel r = SimpleRobot();
  r.cameras[0].extrinsic.translation() = V(0.3, 0, 0);
  TrajectoryEvaluator e(r, w);
  // Projected point (Eq. spec_vis (6)) at body (1.3, 0, 0); nearest objective 0.4 m to its side.
  auto m = e.Evaluate(Line({V(0, 0, 0), V(1, 0, 0)}), {V(1.3, 0.4, 0), V(5, 5, 5)});
  EXPECT_NEAR(m->states[0].d_obj, 0.4, 1e-12);
  EXPECT_NEAR(m->states[1].d_obj, std::hypot(1.0, 0.4), 1e-12);
  EXPECT_NEAR(m->mean_d_obj, 0.5 * (0.4 + std::hypot(1.0, 0.4)), 1e-12);

  // Two cameras: the min over cameras. Aqua2 dual: down camera's point at (0, 0, -1.065).
  TrajectoryEvaluator dual(RobotModel::Aqua2DualCamera(), w);
  auto d = dual.Evaluate(Line({V(0, 0, 0), V(1, 0, 0)}), {V(0, 0, -1.2)});
  EXPECT_NEAR(d->states[0].d_obj, 0.135, 1e-9);
}

TEST(TrajectoryEvaluatorTest, DAlignUsesAverageSegmentLength) {
  const CollisionWorld w = World(Scene{});
  EvaluatorOptions opt;
  opt.align_epsilon = 0.05;
  TrajectoryEvaluator e(SimpleRobot(), w, opt);
  // av(S) = 3 / 2 = 1.5, projected 1.45 ahead: |1.45 - 1| and |1 + 1.45 - 3|.
  auto m = e.Evaluate(Line({V(0, 0, 0), V(1, 0, 0), V(3, 0, 0)}), std::vector<Eigen::Vector3d>{});
  EXPECT_NEAR(m->states[0].d_align, 0.45, 1e-12);
  EXPECT_NEAR(m->states[1].d_align, 0.55, 1e-12);
  EXPECT_TRUE(std::isnan(m->states[2].d_align));
  EXPECT_NEAR(m->mean_d_align, 0.5, 1e-12);
  // Facing +y while the next waypoint is along +x.
  Trajectory t = Line({V(0, 0, 0), V(1, 0, 0)});
  t[0] = Pose::FromXyzRpy(0, 0, 0, 0, 0, kPi / 2);
  EXPECT_NEAR(e.Evaluate(t, std::vector<Eigen::Vector3d>{})->states[0].d_align,
              std::hypot(1.0, 0.95), 1e-12);
}

TEST(TrajectoryEvaluatorTest, BadTrajectoriesNameTheField) {
  const CollisionWorld w = World(Scene{});
  TrajectoryEvaluator e(SimpleRobot(), w);
  EXPECT_EQ(e.Evaluate(Line({V(0, 0, 0)}), std::vector<Eigen::Vector3d>{}).status().message(),
            "trajectory: needs at least 2 states, got 1");
  EXPECT_EQ(e.Evaluate(Line({V(0, 0, 0), V(NAN, 0, 0)}), std::vector<Eigen::Vector3d>{})
                .status()
                .message(),
            "trajectory[1].position: coordinates must be finite");
  Trajectory t = Line({V(0, 0, 0), V(1, 0, 0)});
  t[0].orientation.coeffs() *= 2.0;
  EXPECT_EQ(e.Evaluate(t, std::vector<Eigen::Vector3d>{}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(e.Evaluate(Line({V(0, 0, 0), V(1, 0, 0)}), {V(0, INFINITY, 0)}).status().message(),
            "objectives[0]: coordinates must be finite");
}

}  // namespace
}  // namespace aquavis

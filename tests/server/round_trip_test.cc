// The real aquavis-server over loopback: Plan, ExtractObjectives and EvaluateTrajectory round
// trips, the optimizer's guarantees checked on this side of the wire.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <thread>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/trajectory_evaluator.h"
#include "aquavis/planner/warm_starts.h"
#include "aquavis/program/build_info.h"
#include "aquavis/v1/metadata.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server_process.h"
#include "server_test_util.h"

namespace aquavis::testing {
namespace {

TEST(ServerTest, PlanRoundTripKeepsTheOptimizersGuarantees) {
  ServerProcess server({"--workers", "2"});
  auto stub = server.Stub();
  for (const char* name : {"pillars", "shipwreck", "clutter:3", "narrow_passage"}) {
    SCOPED_TRACE(name);
    const BuiltinScene scene = *MakeBuiltinScene(name);
    v1::PlanResponse vis, nav;
    ASSERT_TRUE(Plan(stub.get(), PlanRequestFor(scene), &vis).ok());
    ASSERT_TRUE(Plan(stub.get(), PlanRequestFor(scene, true), &nav).ok());
    ExpectSafeThroughTheWire(scene, vis);
    ExpectSafeThroughTheWire(scene, nav);
    EXPECT_FALSE(vis.initialization().empty());
    EXPECT_GT(vis.iterations(), 0);
    EXPECT_GT(vis.timings().total(), 0);
    EXPECT_GE(vis.metrics().m(), nav.metrics().m());
    EXPECT_DOUBLE_EQ(vis.time_budget(), 30);  // 60 asked for, capped at --max-budget 30
  }
  // Pillars: perception matters, and the memory comes back for the next call.
  v1::PlanResponse first, again;
  v1::PlanRequest req = PlanRequestFor(PillarsScene());
  ASSERT_TRUE(Plan(stub.get(), req, &first).ok());
  EXPECT_GT(first.memory().objectives_size(), 0);
  EXPECT_GT(first.extracted_size(), 0);
  EXPECT_GE(first.metrics().m(), 0.8);
  // Stateless: the same request gives the same answer, bit for bit.
  ASSERT_TRUE(Plan(stub.get(), req, &again).ok());
  ASSERT_EQ(first.trajectory_size(), again.trajectory_size());
  for (int i = 0; i < first.trajectory_size(); ++i) {
    EXPECT_EQ(first.trajectory(i).pose().position().y(), again.trajectory(i).pose().position().y());
  }
  // The memory fed back: the same clusters merge into it instead of being added.
  *req.mutable_memory() = first.memory();
  ASSERT_TRUE(Plan(stub.get(), req, &again).ok());
  EXPECT_EQ(again.memory_update().added(), 0);
  EXPECT_EQ(again.memory_update().merged(), first.extracted_size());
  // Objectives' points and normals travel both ways: extracted ones carry a normal per point, and
  // a user objective given by points is judged by them (the response returns them last).
  const v1::StoredObjective& stored = first.memory().objectives(0);
  EXPECT_GT(stored.points_size(), 0);
  EXPECT_EQ(stored.normals_size(), stored.points_size());
  ASSERT_GT(first.objective_points_size(), 0);
  EXPECT_EQ(first.objective_points(0).normals_size(), first.objective_points(0).points_size());
  req.clear_memory();
  *req.add_user_objectives() = first.objectives(0);
  *req.add_user_objective_points() = first.objective_points(0);
  ASSERT_TRUE(Plan(stub.get(), req, &again).ok());
  const v1::ObjectivePointSet& mine = again.objective_points(again.objective_points_size() - 1);
  ASSERT_EQ(mine.points_size(), first.objective_points(0).points_size());
  EXPECT_EQ(mine.normals(0).x(), first.objective_points(0).normals(0).x());
}

TEST(ServerTest, ExtractAndEvaluateRoundTrips) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  const BuiltinScene pillars = PillarsScene();
  // ExtractObjectives: DBSCAN plus the memory update.
  v1::ExtractObjectivesRequest ex;
  ex.mutable_features()->set_xyz(convert::EncodeCloud(pillars.scene.feature_cloud));
  v1::ExtractObjectivesResponse exr;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->ExtractObjectives(&ctx, ex, &exr).ok());
  }
  EXPECT_GT(exr.centroids_size(), 0);
  EXPECT_EQ(exr.memory().objectives_size(), exr.centroids_size());
  EXPECT_EQ(exr.memory_update().added(), exr.centroids_size());
  EXPECT_EQ(exr.points_used(), pillars.scene.feature_cloud.size());

  // EvaluateTrajectory: the straight line past the pillars, scored against those objectives,
  // matches the evaluator run here.
  v1::EvaluateTrajectoryRequest ev;
  *ev.mutable_scene() = PlanRequestFor(pillars).scene();
  const Trajectory straight = StraightLine(pillars.start, pillars.goal, 30);
  for (const Pose& p : straight) *ev.add_trajectory() = convert::ToProto(p);
  *ev.mutable_memory() = exr.memory();
  v1::EvaluateTrajectoryResponse evr;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->EvaluateTrajectory(&ctx, ev, &evr).ok());
  }
  auto world = CollisionWorld::Create(pillars.scene);
  ASSERT_TRUE(world.ok());
  std::vector<Eigen::Vector3d> objectives;
  for (const v1::StoredObjective& o : exr.memory().objectives()) {
    objectives.push_back(convert::FromProto(o.position()));
  }
  auto local = TrajectoryEvaluator(RobotModel::Aqua2(), *world).Evaluate(straight, objectives);
  ASSERT_TRUE(local.ok());
  EXPECT_EQ(evr.metrics().m(), local->m);
  EXPECT_EQ(evr.metrics().path_length(), local->path_length);
  EXPECT_EQ(evr.metrics().min_segment_clearance(), local->min_segment_clearance);
  ASSERT_EQ(evr.metrics().states_size(), 30);
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(evr.metrics().states(i).visible_objectives_size(),
              static_cast<int>(local->states[i].visible_objectives.size()));
  }
  EXPECT_EQ(evr.objectives_size(), static_cast<int>(objectives.size()));
  EXPECT_FALSE(evr.unknown().measured());  // no observations, no statement

  // With observations (free water along the line's first 6 m): the unknown-space measure as the
  // planner library computes it, segment by segment.
  Scene observed = pillars.scene;
  for (int i = 0; i <= 60; ++i) observed.observations.free_points.emplace_back(0.1f * i, 0.f, 0.f);
  v1::Scene wire;
  convert::ToProto(observed, &wire);
  *ev.mutable_scene()->mutable_observations() = wire.observations();
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->EvaluateTrajectory(&ctx, ev, &evr).ok());
  }
  const UnknownSpaceReport want =
      MeasureUnknownSpace(ObservedSpace(observed.observations, observed.obstacle_cloud), straight,
                          RobotModel::Aqua2().body_size);
  ASSERT_TRUE(evr.unknown().measured());
  ASSERT_EQ(evr.unknown().segment_unknown_size(), 29);
  for (int i = 0; i < 29; ++i) EXPECT_EQ(evr.unknown().segment_unknown(i), want.segment_unknown[i]);
  EXPECT_EQ(evr.unknown().overall(), want.overall);
  EXPECT_GT(want.overall, 0.5);  // most of the body, and the line's second half, unseen
  EXPECT_LT(want.overall, 1.0);
}

}  // namespace
}  // namespace aquavis::testing

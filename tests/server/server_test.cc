// The real aquavis-server binary over loopback: round trips, the bad-input table, deadlines,
// cancellation, admission control, metrics, health, reflection and worker crashes.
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

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string HealthStatus(const ServerProcess& s, const std::string& service = "") {
  auto stub = grpc::health::v1::Health::NewStub(s.Channel());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  const grpc::Status st = stub->Check(&ctx, req, &resp);
  if (!st.ok()) return "error " + std::to_string(st.error_code());
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(resp.status());
}

// Seconds until the in-flight gauge reads 0 (polled every 2 ms, at most 10 s).
double SecondsUntilIdle(const ServerProcess& s) {
  const auto t0 = Clock::now();
  while (SecondsSince(t0) < 10) {
    const auto m = ParseMetrics(HttpGet(s.metrics_port(), "/metrics"));
    if (m.count("aquavis_in_flight_requests") && Metric(m, "aquavis_in_flight_requests") == 0) {
      return SecondsSince(t0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return SecondsSince(t0);
}

grpc::Status Plan(v1::PlannerService::Stub* stub, const v1::PlanRequest& req,
                  v1::PlanResponse* resp, double deadline_s = 300) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::duration_cast<std::chrono::system_clock::duration>(
                       std::chrono::duration<double>(deadline_s)));
  return stub->Plan(&ctx, req, resp);
}

// The optimizer's guarantee, checked on this side of the wire: a reported-safe trajectory clears
// every obstacle over every segment by d_safe - 1 cm.
void ExpectSafeThroughTheWire(const BuiltinScene& scene, const v1::PlanResponse& resp) {
  ASSERT_TRUE(resp.outcome() == v1::PlanResponse::CONVERGED ||
              resp.outcome() == v1::PlanResponse::CONVERGED_AFTER_RETRY)
      << v1::PlanResponse::Outcome_Name(resp.outcome()) << ": " << resp.reason();
  ASSERT_EQ(resp.trajectory_size(), 30);
  ASSERT_EQ(resp.waypoints_size(), 30);
  Trajectory t;
  for (const v1::TimedPose& p : resp.trajectory()) {
    Pose pose;
    ASSERT_TRUE(convert::FromProto("trajectory", p.pose(), &pose).ok());
    t.push_back(pose);
  }
  auto world = CollisionWorld::Create(scene.scene);
  ASSERT_TRUE(world.ok());
  EvaluatorOptions eo;
  eo.clearance_tolerance = 0.01;
  const RobotModel robot = RobotModel::Aqua2();
  TrajectoryEvaluator e(robot, *world, eo);
  auto m = e.Evaluate(t, {});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->collision_free);
  EXPECT_GE(m->min_segment_clearance, robot.clearance - 0.01);
  EXPECT_NEAR(resp.metrics().min_segment_clearance(), m->min_segment_clearance, 1e-9);
  EXPECT_LT((t.front().position - scene.start.position).norm(), 1e-12);
  EXPECT_LT((t.back().position - scene.goal).norm(), 1e-12);
  EXPECT_NEAR(resp.trajectory(29).time(), m->path_length / robot.speed, 1e-9);
}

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
}

// ---- the bad-input table ----------------------------------------------------------------------

struct BadCase {
  const char* name;
  std::function<void(v1::PlanRequest&)> mutate;
  grpc::StatusCode code;
  std::string message;  // exact, or a prefix when it ends with "..."
};

void ExpectMessage(const std::string& got, const std::string& want) {
  if (want.size() > 3 && want.compare(want.size() - 3, 3, "...") == 0) {
    EXPECT_EQ(got.substr(0, want.size() - 3), want.substr(0, want.size() - 3)) << got;
  } else {
    EXPECT_EQ(got, want);
  }
}

std::string Floats(std::initializer_list<float> v) {
  std::string s(v.size() * 4, '\0');
  std::memcpy(s.data(), v.begin(), s.size());
  return s;
}

v1::Camera* AddCamera(v1::Robot* r) {
  v1::Camera* c = r->add_cameras();
  c->set_hfov(1.0);
  c->set_vfov(1.0);
  return c;
}

TEST(ServerTest, BadInputGetsItsCodeAndTheFieldNamed) {
  ServerProcess server(
      {"--workers", "1", "--max-points", "30000", "--max-message-bytes", "1000000"});
  auto stub = server.Stub();
  using C = grpc::StatusCode;
  const double nan = std::nan(""), inf = INFINITY;
  const std::vector<BadCase> cases = {
      {"nan start", [&](auto& r) { r.mutable_start()->mutable_position()->set_x(nan); },
       C::INVALID_ARGUMENT, "start.position: coordinates must be finite"},
      {"inf goal", [&](auto& r) { r.mutable_goal()->set_z(inf); }, C::INVALID_ARGUMENT,
       "goal: coordinates must be finite"},
      {"no start", [](auto& r) { r.clear_start(); }, C::INVALID_ARGUMENT, "start: required"},
      {"no goal", [](auto& r) { r.clear_goal(); }, C::INVALID_ARGUMENT, "goal: required"},
      {"goal equals start", [](auto& r) { *r.mutable_goal() = r.start().position(); },
       C::INVALID_ARGUMENT, "goal: must differ from start.position (by >= 1 mm)"},
      {"non-unit quaternion", [](auto& r) { r.mutable_start()->mutable_orientation()->set_w(2); },
       C::INVALID_ARGUMENT, "start.orientation: must be a unit quaternion, got norm 2"},
      {"nan quaternion", [&](auto& r) { r.mutable_start()->mutable_orientation()->set_x(nan); },
       C::INVALID_ARGUMENT, "start.orientation: must be a unit quaternion, got norm nan"},
      {"cloud not a multiple of 12",
       [](auto& r) { r.mutable_scene()->mutable_obstacle_cloud()->set_xyz(std::string(13, 'a')); },
       C::INVALID_ARGUMENT,
       "scene.obstacle_cloud.xyz: byte length 13 is not a multiple of 12 (packed float32 x, y, z)"},
      {"nan feature point",
       [&](auto& r) {
         r.mutable_scene()->mutable_feature_cloud()->set_xyz(Floats({1, 2, 3, 4, float(nan), 6}));
       },
       C::INVALID_ARGUMENT, "scene.feature_cloud[1]: coordinates must be finite"},
      {"inf obstacle point",
       [&](auto& r) {
         r.mutable_scene()->mutable_obstacle_cloud()->set_xyz(Floats({float(inf), 2, 3}));
       },
       C::INVALID_ARGUMENT, "scene.obstacle_cloud[0]: coordinates must be finite"},
      {"zero voxel size",
       [](auto& r) {
         r.mutable_scene()->mutable_obstacle_cloud()->set_xyz(Floats({30, 30, 30}));
         r.mutable_scene()->set_voxel_size(0);
       },
       C::INVALID_ARGUMENT, "scene.voxel_size: must be in (0, 100000] m, got 0"},
      {"negative radius", [](auto& r) { r.mutable_scene()->mutable_obstacles(0)->set_radius(-1); },
       C::INVALID_ARGUMENT, "scene.obstacles[0].radius: must be in (0, 100000] m, got -1"},
      {"unspecified obstacle type",
       [](auto& r) {
         r.mutable_scene()->add_obstacles()->set_type(v1::Obstacle::TYPE_UNSPECIFIED);
       },
       C::INVALID_ARGUMENT,
       "scene.obstacles[3].type: must be BOX, SPHERE, CYLINDER or MESH, got 0"},
      {"mesh index out of range",
       [](auto& r) {
         v1::Obstacle* m = r.mutable_scene()->add_obstacles();
         m->set_type(v1::Obstacle::MESH);
         for (int i = 0; i < 3; ++i) m->add_vertices()->set_x(20 + i);
         for (int i : {0, 1, 5}) m->add_triangles(i);
       },
       C::INVALID_ARGUMENT,
       "scene.obstacles[3].triangles[2]: vertex index 5 out of range (3 vertices)"},
      {"hfov out of range",
       [](auto& r) {
         AddCamera(r.mutable_robot());
         AddCamera(r.mutable_robot())->set_hfov(4.2);
       },
       C::INVALID_ARGUMENT, "robot.cameras[1].hfov: must be in (0, pi), got 4.2"},
      {"zero vfov", [](auto& r) { AddCamera(r.mutable_robot())->set_vfov(0); }, C::INVALID_ARGUMENT,
       "robot.cameras[0].vfov: must be in (0, pi), got 0"},
      {"zero cameras with v_w > 0", [](auto& r) { r.mutable_robot()->set_preset(""); },
       C::INVALID_ARGUMENT, "robot.cameras: v_w > 0 needs at least one camera"},
      {"unknown preset", [](auto& r) { r.mutable_robot()->set_preset("aqua3"); },
       C::INVALID_ARGUMENT, "robot.preset: unknown preset 'aqua3' (known: aqua2, aqua2_dual)"},
      {"negative body size",
       [](auto& r) {
         r.mutable_robot()->set_preset("aqua2");
         r.mutable_robot()->mutable_body_size()->set_x(-0.65);
       },
       C::INVALID_ARGUMENT, "robot.body_size.x: must be finite and > 0, got -0.65"},
      {"negative clearance",
       [](auto& r) {
         r.mutable_robot()->set_preset("aqua2");
         r.mutable_robot()->set_clearance(-1);
       },
       C::INVALID_ARGUMENT, "robot.clearance: must be finite and >= 0, got -1"},
      {"zero speed",
       [](auto& r) {
         r.mutable_robot()->set_preset("aqua2");
         r.mutable_robot()->set_speed(0);
       },
       C::INVALID_ARGUMENT, "robot.speed: must be finite and > 0, got 0"},
      {"negative v_w", [](auto& r) { r.mutable_weights()->set_v_w(-1); }, C::INVALID_ARGUMENT,
       "weights.v_w: must be finite and >= 0, got -1"},
      {"nan t_w", [&](auto& r) { r.mutable_weights()->set_t_w(nan); }, C::INVALID_ARGUMENT,
       "weights.t_w: must be finite and >= 0, got nan"},
      {"two states", [](auto& r) { r.mutable_options()->set_states(2); }, C::INVALID_ARGUMENT,
       "options.states: must be in [3, 500], got 2"},
      {"zero budget", [](auto& r) { r.mutable_options()->set_time_budget(0); }, C::INVALID_ARGUMENT,
       "options.time_budget: must be in (0, 3600] seconds, got 0"},
      {"zero iterations", [](auto& r) { r.mutable_options()->set_max_iterations(0); },
       C::INVALID_ARGUMENT, "options.max_iterations: must be in [1, 100000], got 0"},
      {"unknown collision form",
       [](auto& r) {
         r.mutable_options()->set_collision(static_cast<v1::PlanOptions::CollisionForm>(7));
       },
       C::INVALID_ARGUMENT, "options.collision: unknown value 7"},
      {"zero eps", [](auto& r) { r.mutable_extraction()->set_eps(0); }, C::INVALID_ARGUMENT,
       "extraction.eps: must be finite and > 0, got 0"},
      {"zero min_points", [](auto& r) { r.mutable_extraction()->set_min_points(0); },
       C::INVALID_ARGUMENT, "extraction.min_points: must be >= 1, got 0"},
      {"nan user objective", [&](auto& r) { r.add_user_objectives()->set_y(nan); },
       C::INVALID_ARGUMENT, "user_objectives[0]: coordinates must be finite"},
      {"duplicate memory stamps",
       [](auto& r) {
         for (int i = 0; i < 2; ++i) r.mutable_memory()->add_objectives()->set_stamp(7);
       },
       C::INVALID_ARGUMENT, "memory.objectives[1].stamp: duplicate stamp 7"},
      {"memory over capacity",
       [](auto& r) {
         r.mutable_extraction()->set_memory_capacity(1);
         for (int i = 0; i < 2; ++i) r.mutable_memory()->add_objectives()->set_stamp(i);
       },
       C::INVALID_ARGUMENT,
       "memory.objectives: holds 2 objectives, more than extraction.memory_capacity 1"},
      {"start in collision",
       [](auto& r) {
         r.mutable_start()->mutable_position()->set_y(2.0);
         r.mutable_start()->mutable_position()->set_x(6);
       },
       C::FAILED_PRECONDITION, "start is ..."},
      {"goal in collision",
       [](auto& r) {
         r.mutable_goal()->set_x(6);
         r.mutable_goal()->set_y(2.2);
       },
       C::FAILED_PRECONDITION, "goal is ..."},
      {"too many points",
       [](auto& r) {
         r.mutable_scene()->clear_obstacle_cloud();
         r.mutable_scene()->mutable_feature_cloud()->set_xyz(std::string(12 * 30001, '\0'));
       },
       C::RESOURCE_EXHAUSTED,
       "scene: 30001 points over all clouds, more than the server's limit of 30000 "
       "(--max-points)"},
      {"message too large",
       [](auto& r) {
         r.mutable_scene()->mutable_feature_cloud()->set_xyz(std::string(1200000, '\0'));
       },
       C::RESOURCE_EXHAUSTED, "Received message larger than max (..."},
  };
  ASSERT_GE(cases.size(), 25u);
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    v1::PlanRequest req = PlanRequestFor(PillarsScene());
    c.mutate(req);
    v1::PlanResponse resp;
    const auto t0 = Clock::now();
    const grpc::Status st = Plan(stub.get(), req, &resp);
    EXPECT_EQ(st.error_code(), c.code) << st.error_message();
    ExpectMessage(st.error_message(), c.message);
    EXPECT_LT(SecondsSince(t0), 30.0);
  }
  // Bytes that are not a PlanRequest at all, through a generic stub.
  {
    grpc::GenericStub generic(server.Channel());
    grpc::ClientContext ctx;
    const std::string junk = "\xff\xff\xff\xff not a protobuf";
    grpc::Slice slice(junk);
    grpc::ByteBuffer in(&slice, 1), out;
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    grpc::Status st;
    generic.UnaryCall(&ctx, "/aquavis.v1.PlannerService/Plan", grpc::StubOptions(), &in, &out,
                      [&](grpc::Status s) {
                        std::lock_guard<std::mutex> lock(mu);
                        st = s;
                        done = true;
                        cv.notify_all();
                      });
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return done; });
    EXPECT_EQ(st.error_code(), C::INVALID_ARGUMENT);
    EXPECT_EQ(st.error_message(), "request: the bytes do not parse as aquavis.v1.PlanRequest");
  }
  // The other methods validate the same way.
  {
    v1::ExtractObjectivesRequest ex;
    ex.mutable_features()->set_xyz(std::string(7, 'x'));
    v1::ExtractObjectivesResponse r;
    grpc::ClientContext ctx;
    const grpc::Status st = stub->ExtractObjectives(&ctx, ex, &r);
    EXPECT_EQ(st.error_code(), C::INVALID_ARGUMENT);
    EXPECT_EQ(st.error_message(),
              "features.xyz: byte length 7 is not a multiple of 12 (packed float32 x, y, z)");
  }
  {
    v1::EvaluateTrajectoryRequest ev;
    ev.add_trajectory();
    v1::EvaluateTrajectoryResponse r;
    grpc::ClientContext ctx;
    const grpc::Status st = stub->EvaluateTrajectory(&ctx, ev, &r);
    EXPECT_EQ(st.error_code(), C::INVALID_ARGUMENT);
    EXPECT_EQ(st.error_message(), "trajectory: needs at least 2 states, got 1");
  }
  // Still healthy, and still planning.
  EXPECT_EQ(HealthStatus(server), "SERVING");
  v1::PlanResponse ok;
  EXPECT_TRUE(Plan(stub.get(), PlanRequestFor(PillarsScene()), &ok).ok());
  EXPECT_EQ(ok.outcome(), v1::PlanResponse::CONVERGED);
  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  EXPECT_EQ(Metric(m, "aquavis_rejected_requests_total{reason=\"invalid\"}"),
            static_cast<double>(cases.size()) - 4 + 3);  // minus 2 FAILED_PRECONDITION, 2 size
  EXPECT_EQ(Metric(m, "aquavis_rejected_requests_total{reason=\"too_large\"}"), 1);
}

// ---- deadlines, cancellation, admission ---------------------------------------------------

TEST(ServerTest, DeadlineStopsTheSolveAndFreesTheWorker) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  v1::PlanResponse resp;
  const auto t0 = Clock::now();
  const grpc::Status st = Plan(stub.get(), SlowPlanRequest(), &resp, 0.2);
  const double elapsed = SecondsSince(t0);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << st.error_message();
  EXPECT_GE(elapsed, 0.17);  // the plan stops 20 ms before the deadline, the answer follows
  EXPECT_LT(elapsed, 0.35);
  // The worker is free right after (the stop latency itself, 50 ms or less in a release build, is
  // measured by bench/service_bench; sanitizers make everything several times slower).
  EXPECT_LT(SecondsUntilIdle(server), 1.5);
  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  EXPECT_EQ(Metric(m, "aquavis_requests_total{code=\"DEADLINE_EXCEEDED\",method=\"Plan\"}"), 1);
  v1::PlanResponse ok;
  EXPECT_TRUE(Plan(stub.get(), PlanRequestFor(PillarsScene()), &ok).ok());
}

TEST(ServerTest, ATimeBudgetBelowTheDeadlineGivesTheBestSoFar) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  v1::PlanRequest req = SlowPlanRequest();
  req.mutable_options()->set_time_budget(0.3);
  v1::PlanResponse resp;
  const grpc::Status st = Plan(stub.get(), req, &resp, 30);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_TRUE(resp.outcome() == v1::PlanResponse::TIME_LIMIT_SAFE ||
              resp.outcome() == v1::PlanResponse::NO_SAFE_TRAJECTORY)
      << v1::PlanResponse::Outcome_Name(resp.outcome());
  EXPECT_EQ(resp.stop_reason(), "deadline");
  EXPECT_DOUBLE_EQ(resp.time_budget(), 0.3);
}

TEST(ServerTest, ClientCancelStopsTheSolveAndFreesTheWorker) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ctx.TryCancel();
  });
  v1::PlanResponse resp;
  const auto t0 = Clock::now();
  const grpc::Status st = stub->Plan(&ctx, SlowPlanRequest(), &resp);
  canceller.join();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_LT(SecondsSince(t0), 0.4);
  // The server side: the worker is free right after (latency figures: bench/service_bench).
  EXPECT_LT(SecondsUntilIdle(server), 1.5);
  v1::PlanResponse ok;
  EXPECT_TRUE(Plan(stub.get(), PlanRequestFor(PillarsScene()), &ok).ok());
  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  EXPECT_EQ(Metric(m, "aquavis_requests_total{code=\"CANCELLED\",method=\"Plan\"}"), 1);
}

TEST(ServerTest, OverloadRefusesExactlyTheExcessAtOnce) {
  // 2 workers and a queue of 1: 3 calls are admitted, the other 3 of 6 are refused.
  ServerProcess server({"--workers", "2", "--queue", "1"});
  constexpr int kCalls = 6;
  std::vector<grpc::Status> status(kCalls);
  std::vector<double> seconds(kCalls);
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  for (int i = 0; i < kCalls; ++i) contexts.push_back(std::make_unique<grpc::ClientContext>());
  std::vector<std::thread> threads;
  for (int i = 0; i < kCalls; ++i) {
    threads.emplace_back([&, i] {
      auto stub = server.Stub();
      v1::PlanResponse resp;
      const auto t0 = Clock::now();
      status[i] = stub->Plan(contexts[i].get(), SlowPlanRequest(), &resp);
      seconds[i] = SecondsSince(t0);
    });
  }
  // The refused ones come back quickly; then cancel the slow ones.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  for (auto& c : contexts) c->TryCancel();
  for (auto& t : threads) t.join();
  int refused = 0, cancelled = 0;
  for (int i = 0; i < kCalls; ++i) {
    if (status[i].error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
      ++refused;
      EXPECT_LT(seconds[i], 2.0);
      EXPECT_NE(status[i].error_message().find("at capacity"), std::string::npos);
    } else {
      EXPECT_EQ(status[i].error_code(), grpc::StatusCode::CANCELLED) << status[i].error_message();
      ++cancelled;
    }
  }
  EXPECT_EQ(refused, 3);
  EXPECT_EQ(cancelled, 3);
  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  EXPECT_EQ(Metric(m, "aquavis_rejected_requests_total{reason=\"capacity\"}"), 3);
}

TEST(ServerTest, AQueuedPlanSaysHowLongItWaited) {
  // 1 worker: of two 0.4 s plans sent together, one waits for the other; its timings.queued says
  // so (the front end adds it to the worker's answer), the other's is near 0.
  ServerProcess server({"--workers", "1", "--queue", "2"});
  v1::PlanRequest slow = SlowPlanRequest();
  slow.mutable_options()->set_time_budget(0.4);
  std::vector<v1::PlanResponse> resp(2);
  std::vector<grpc::Status> status(2);
  std::vector<std::thread> threads;
  for (int i = 0; i < 2; ++i) {
    threads.emplace_back([&, i] {
      grpc::ClientContext ctx;
      status[i] = server.Stub()->Plan(&ctx, slow, &resp[i]);
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_TRUE(status[0].ok() && status[1].ok()) << status[0].error_message();
  const double q0 = resp[0].timings().queued(), q1 = resp[1].timings().queued();
  EXPECT_LT(std::min(q0, q1), 0.05);
  EXPECT_GT(std::max(q0, q1), 0.3);
  // Everything else of the worker's answer is intact.
  for (const auto& r : resp) {
    EXPECT_GT(r.timings().total(), 0.3);
    EXPECT_NE(r.outcome(), v1::PlanResponse::OUTCOME_UNSPECIFIED);
  }
}

// ---- metrics, health, reflection, crashes ------------------------------------------------------

TEST(ServerTest, MetricsMoveByExactlyTheRequestsMade) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  const auto before = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  ASSERT_FALSE(before.empty());
  const v1::PlanRequest req = PlanRequestFor(PillarsScene());
  const double points = static_cast<double>(convert::RequestPoints(req));
  for (int i = 0; i < 3; ++i) {
    v1::PlanResponse r;
    ASSERT_TRUE(Plan(stub.get(), req, &r).ok());
  }
  v1::PlanRequest bad = req;
  bad.mutable_options()->set_states(1);
  v1::PlanResponse r;
  EXPECT_FALSE(Plan(stub.get(), bad, &r).ok());
  const auto after = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  auto delta = [&](const std::string& k) { return Metric(after, k) - Metric(before, k); };
  EXPECT_EQ(delta("aquavis_requests_total{code=\"OK\",method=\"Plan\"}"), 3);
  EXPECT_EQ(delta("aquavis_requests_total{code=\"INVALID_ARGUMENT\",method=\"Plan\"}"), 1);
  EXPECT_EQ(delta("aquavis_request_duration_seconds_count{method=\"Plan\"}"), 4);
  EXPECT_EQ(delta("aquavis_stage_duration_seconds_count{stage=\"optimization\"}"), 3);
  EXPECT_EQ(delta("aquavis_solver_iterations_count"), 3);
  EXPECT_EQ(delta("aquavis_visibility_ratio_count"), 3);
  EXPECT_EQ(delta("aquavis_plan_outcomes_total{outcome=\"CONVERGED\"}"), 3);
  EXPECT_EQ(delta("aquavis_points_received_total"), 3 * points);
  EXPECT_EQ(delta("aquavis_rejected_requests_total{reason=\"invalid\"}"), 1);
  EXPECT_GT(delta("aquavis_received_bytes_total"), 4 * points * 12);
  EXPECT_GT(delta("aquavis_objectives_extracted_total"), 0);
  EXPECT_EQ(Metric(after, "aquavis_workers"), 1);
  EXPECT_EQ(Metric(after, "aquavis_in_flight_requests"), 0);
  EXPECT_EQ(Metric(after, "aquavis_queued_requests"), 0);
  // One structured log line per request.
  const std::string log = server.Log();
  int lines = 0;
  for (std::size_t p = 0; (p = log.find("\"msg\":\"request\"", p)) != std::string::npos; ++p) {
    ++lines;
  }
  EXPECT_EQ(lines, 4);
  EXPECT_NE(log.find("\"code\":\"INVALID_ARGUMENT\""), std::string::npos);
  EXPECT_NE(log.find("\"outcome\":\"CONVERGED\""), std::string::npos);
}

TEST(ServerTest, HealthGoesServingWhenWarm) {
  ServerProcess server({"--workers", "1"});
  EXPECT_EQ(HealthStatus(server), "SERVING");
  EXPECT_EQ(HealthStatus(server, "aquavis.v1.PlannerService"), "SERVING");
}

TEST(ServerTest, ReflectionListsTheService) {
  ServerProcess server({"--workers", "1"});
  // grpc.reflection.v1alpha by hand: list_services over the bidirectional stream.
  grpc::GenericStub generic(server.Channel());
  grpc::ClientContext ctx;
  grpc::CompletionQueue cq;
  auto call = generic.PrepareCall(
      &ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag;
  bool ok;
  call->StartCall(reinterpret_cast<void*>(1));
  ASSERT_TRUE(cq.Next(&tag, &ok) && ok);
  // ServerReflectionRequest{ list_services = "" }: field 7, length-delimited, empty.
  const std::string req("\x3a\x00", 2);
  grpc::Slice slice(req);
  grpc::ByteBuffer out(&slice, 1);
  call->Write(out, reinterpret_cast<void*>(2));
  ASSERT_TRUE(cq.Next(&tag, &ok) && ok);
  grpc::ByteBuffer in;
  call->Read(&in, reinterpret_cast<void*>(3));
  ASSERT_TRUE(cq.Next(&tag, &ok) && ok);
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(in.Dump(&slices).ok());
  std::string bytes;
  for (auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  EXPECT_NE(bytes.find("aquavis.v1.PlannerService"), std::string::npos);
  EXPECT_NE(bytes.find("grpc.health.v1.Health"), std::string::npos);
  call->WritesDone(reinterpret_cast<void*>(4));
  ASSERT_TRUE(cq.Next(&tag, &ok));
  grpc::Status st;
  call->Finish(&st, reinterpret_cast<void*>(5));
  ASSERT_TRUE(cq.Next(&tag, &ok));
  EXPECT_TRUE(st.ok()) << st.error_message();
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
}

TEST(ServerTest, AWorkerCrashFailsOnlyItsRequest) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  const std::vector<pid_t> workers = server.Workers();
  ASSERT_EQ(workers.size(), 1u);
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(workers[0], SIGSEGV);
  });
  v1::PlanResponse resp;
  const grpc::Status st = Plan(stub.get(), SlowPlanRequest(), &resp, 120);
  killer.join();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INTERNAL);
  // "was killed by signal 11 (Segmentation fault)"; under a sanitizer its handler reports the
  // fault first and the worker aborts or exits instead.
  EXPECT_EQ(
      st.error_message().rfind("the solver worker (pid " + std::to_string(workers[0]) + ")", 0), 0u)
      << st.error_message();
  EXPECT_NE(st.error_message().find("restarted"), std::string::npos);
  // The server is still up and the next request is served by the new worker.
  v1::PlanResponse ok;
  const grpc::Status next = Plan(stub.get(), PlanRequestFor(PillarsScene()), &ok);
  EXPECT_TRUE(next.ok()) << next.error_message();
  EXPECT_EQ(HealthStatus(server), "SERVING");
  const std::vector<pid_t> now = server.Workers();
  ASSERT_EQ(now.size(), 1u);
  EXPECT_NE(now[0], workers[0]);
  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  EXPECT_EQ(Metric(m, "aquavis_worker_restarts_total{reason=\"died_running\"}"), 1);
}

TEST(ServerTest, ATakenMetricsPortIsAClearStartupError) {
  ServerProcess first({"--workers", "1"});
  const std::string cmd = std::string(AQUAVIS_SERVER_BINARY) +
                          " --listen 127.0.0.1:0 --workers 1 --metrics-address 127.0.0.1:" +
                          std::to_string(first.metrics_port()) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = ::pclose(p);
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_NE(out.find("--metrics-address 127.0.0.1:" + std::to_string(first.metrics_port()) +
                     ": cannot listen"),
            std::string::npos)
      << out;
}

// The build the server is: its first log line, the aquavis_build_info gauge, and the
// aquavis-server-version response header on answers and on errors alike.
TEST(ServerTest, TheServerSaysWhichBuildItIs) {
  ServerProcess server({"--workers", "1"});
  const program::BuildInfo& b = program::GetBuildInfo();
  const std::string tag = program::VersionTag();
  const std::string log = server.Log();
  const std::string first = log.substr(0, log.find('\n'));
  EXPECT_NE(first.find("aquavis-server " + tag + " starting"), std::string::npos) << log;
  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  const std::string gauge = std::string("aquavis_build_info{grpc=\"") + b.grpc + "\",ipopt=\"" +
                            b.ipopt + "\",revision=\"" + b.revision + "\",version=\"" + b.version +
                            "\"}";
  EXPECT_EQ(Metric(m, gauge), 1) << gauge;
  int build_info_series = 0;
  for (const auto& [key, value] : m) build_info_series += key.rfind("aquavis_build_info", 0) == 0;
  EXPECT_EQ(build_info_series, 1);

  auto stub = server.Stub();
  for (int states : {20, 1}) {  // an answer, then INVALID_ARGUMENT
    v1::PlanRequest req = PlanRequestFor(PillarsScene());
    req.mutable_options()->set_states(states);
    grpc::ClientContext ctx;
    v1::PlanResponse r;
    const grpc::Status st = stub->Plan(&ctx, req, &r);
    EXPECT_EQ(st.ok(), states == 20) << st.error_message();
    const auto& headers = ctx.GetServerInitialMetadata();
    const auto it = headers.find(v1::kServerVersionHeader);
    ASSERT_NE(it, headers.end()) << "states " << states;
    EXPECT_EQ(std::string(it->second.data(), it->second.size()), tag);
  }
}

// promtool (Prometheus's own linter) finds nothing to say about a scrape taken after plans, an
// evaluation and an error, so every family has samples.
TEST(ServerTest, MetricsLintCleanWithPromtool) {
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  v1::PlanRequest req = PlanRequestFor(PillarsScene());
  v1::PlanResponse r;
  ASSERT_TRUE(Plan(stub.get(), req, &r).ok());
  req.mutable_options()->set_states(1);
  EXPECT_FALSE(Plan(stub.get(), req, &r).ok());
  const std::string scrape = HttpGet(server.metrics_port(), "/metrics");
  ASSERT_NE(scrape.find("aquavis_visibility_ratio_count"), std::string::npos);
  const std::string file = ::testing::TempDir() + "/aquavis_metrics.txt";
  std::ofstream(file) << scrape;
  FILE* p = ::popen(("promtool check metrics < " + file + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  ASSERT_NE(WEXITSTATUS(status), 127) << "promtool is not installed (deploy/install-deps.sh)";
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_EQ(out, "") << "promtool check metrics warns:\n" << out;
}

TEST(ServerTest, BadFlagsNameTheFlag) {
  for (const auto& [flag, want] : std::vector<std::pair<std::string, std::string>>{
           {"--workers 0", "--workers: must be an integer in [1, 256], got 0"},
           {"--max-budget -1", "--max-budget: must be a number in (0, 3600], got -1"},
           {"--tls-cert /nonexistent --tls-key /nonexistent", "--tls-cert: cannot read"},
           {"--frobnicate", "--frobnicate: unknown flag"}}) {
    const std::string cmd = std::string(AQUAVIS_SERVER_BINARY) + " " + flag + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    EXPECT_EQ(WEXITSTATUS(::pclose(p)), 2) << flag;
    EXPECT_NE(out.find(want), std::string::npos) << flag << ": " << out;
  }
}

}  // namespace
}  // namespace aquavis::testing

// The real aquavis-server over loopback: the bad-input table (every refused field named, its
// code, the server unharmed).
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

}  // namespace
}  // namespace aquavis::testing

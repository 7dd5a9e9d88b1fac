// Helpers the service tests share (the real server over loopback): health, waiting for idle,
// a Plan call with a deadline, and the optimizer's guarantee checked on this side of the wire.
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/trajectory_evaluator.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server_process.h"

namespace aquavis::testing {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;

inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline std::string HealthStatus(const ServerProcess& s, const std::string& service = "") {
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
inline double SecondsUntilIdle(const ServerProcess& s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (SecondsSince(t0) < 10) {
    const auto m = ParseMetrics(HttpGet(s.metrics_port(), "/metrics"));
    if (m.count("aquavis_in_flight_requests") && Metric(m, "aquavis_in_flight_requests") == 0) {
      return SecondsSince(t0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return SecondsSince(t0);
}

inline grpc::Status Plan(v1::PlannerService::Stub* stub, const v1::PlanRequest& req,
                         v1::PlanResponse* resp, double deadline_s = 300) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::duration_cast<std::chrono::system_clock::duration>(
                       std::chrono::duration<double>(deadline_s)));
  return stub->Plan(&ctx, req, resp);
}

// The optimizer's guarantee, checked on this side of the wire: a reported-safe trajectory clears
// every obstacle over every segment by d_safe - 1 cm.
inline void ExpectSafeThroughTheWire(const BuiltinScene& scene, const v1::PlanResponse& resp) {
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
  auto m = e.Evaluate(t, std::vector<Eigen::Vector3d>{});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->collision_free);
  EXPECT_GE(m->min_segment_clearance, robot.clearance - 0.01);
  EXPECT_NEAR(resp.metrics().min_segment_clearance(), m->min_segment_clearance, 1e-9);
  EXPECT_LT((t.front().position - scene.start.position).norm(), 1e-12);
  EXPECT_LT((t.back().position - scene.goal).norm(), 1e-12);
  EXPECT_NEAR(resp.trajectory(29).time(), m->path_length / robot.speed, 1e-9);
}

}  // namespace aquavis::testing

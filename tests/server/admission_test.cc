// The real aquavis-server over loopback: deadlines, budgets, client cancels, overload and the
// queue.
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

}  // namespace
}  // namespace aquavis::testing

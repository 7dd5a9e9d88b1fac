// Worker faults injected into a real server (one worker): a worker killed while idle is replaced
// before any request reaches it; a request whose worker died before accepting it is retried once
// and answered; a worker that stops answering (SIGSTOP) is killed once its call has run its
// budget plus --worker-hang-margin, and the pool goes on.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <future>
#include <thread>

#include "server_process.h"

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;

grpc::Status Plan(ServerProcess& server, const v1::PlanRequest& req, double deadline_s) {
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int>(deadline_s * 1000)));
  v1::PlanResponse resp;
  return stub->Plan(&ctx, req, &resp);
}

pid_t OnlyWorker(const ServerProcess& server) {
  const std::vector<pid_t> w = server.Workers();
  return w.size() == 1 ? w[0] : -1;
}

TEST(WorkerFaultsTest, AWorkerKilledWhileIdleIsReplacedBeforeARequestReachesIt) {
  ServerProcess server({"--workers", "1"});
  const pid_t old = OnlyWorker(server);
  ASSERT_GT(old, 0);
  ASSERT_EQ(::kill(old, SIGKILL), 0);
  // No request is sent: the pool notices the death on its own and starts a replacement.
  ASSERT_TRUE(WaitFor(
      [&] { return MetricNow(server, "aquavis_worker_restarts_total{reason=\"died_idle\"}") == 1; },
      60));
  EXPECT_TRUE(WaitFor([&] { return OnlyWorker(server) > 0 && OnlyWorker(server) != old; }, 60));
  const grpc::Status st = Plan(server, PlanRequestFor(OpenWaterScene()), 120);
  EXPECT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(MetricNow(server, "aquavis_worker_retries_total"), 0);
  EXPECT_EQ(MetricNow(server, "aquavis_worker_restarts_total{reason=\"died_running\"}"), 0);
}

TEST(WorkerFaultsTest, ARequestWhoseWorkerDiedBeforeAcceptingItIsRetriedOnce) {
  ServerProcess server({"--workers", "1"});
  const pid_t old = OnlyWorker(server);
  ASSERT_GT(old, 0);
  // Stopped, the worker looks alive to the idle check but never reads the request; killed once
  // the request is on its way, it dies without having accepted it.
  ASSERT_EQ(::kill(old, SIGSTOP), 0);
  auto call = std::async(std::launch::async,
                         [&] { return Plan(server, PlanRequestFor(OpenWaterScene()), 120); });
  ASSERT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") == 1; }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(::kill(old, SIGKILL), 0);
  const grpc::Status st = call.get();
  EXPECT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(MetricNow(server, "aquavis_worker_retries_total"), 1);
  EXPECT_EQ(MetricNow(server, "aquavis_worker_restarts_total{reason=\"died_idle\"}"), 1);
  EXPECT_EQ(MetricNow(server, "aquavis_worker_restarts_total{reason=\"died_running\"}"), 0);
  EXPECT_EQ(MetricNow(server, "aquavis_requests_total{code=\"OK\",method=\"Plan\"}"), 1);
}

TEST(WorkerFaultsTest, AHungWorkerIsKilledAfterTheBudgetPlusTheMargin) {
  ServerProcess server({"--workers", "1", "--worker-hang-margin", "1.5"});
  const pid_t old = OnlyWorker(server);
  ASSERT_GT(old, 0);
  ASSERT_EQ(::kill(old, SIGSTOP), 0);
  v1::PlanRequest req = PlanRequestFor(OpenWaterScene());
  req.mutable_options()->set_time_budget(0.5);
  const auto t0 = Clock::now();
  const grpc::Status st = Plan(server, req, 120);
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_NE(st.error_message().find("did not answer within its budget plus the hang margin"),
            std::string::npos)
      << st.error_message();
  EXPECT_GE(waited, 2.0);   // 0.5 s budget + 1.5 s margin
  EXPECT_LT(waited, 60.0);  // not the call's deadline
  EXPECT_EQ(MetricNow(server, "aquavis_worker_restarts_total{reason=\"hung\"}"), 1);
  // The stopped process is gone (killed and reaped), a fresh one serves the next call.
  EXPECT_TRUE(WaitFor([&] { return OnlyWorker(server) > 0 && OnlyWorker(server) != old; }, 60));
  const grpc::Status next = Plan(server, PlanRequestFor(OpenWaterScene()), 120);
  EXPECT_TRUE(next.ok()) << next.error_message();
  EXPECT_EQ(MetricNow(server, "aquavis_in_flight_requests"), 0);
}

}  // namespace
}  // namespace aquavis::testing

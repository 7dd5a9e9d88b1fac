// Graceful shutdown of the real server: SIGTERM while plans run.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <thread>

#include "server_process.h"

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;

// In-flight calls shorter than the grace period complete OK; calls after the signal are refused;
// the process exits 0 within grace + 1 s.
TEST(ShutdownTest, SigtermDrainsInFlightCallsAndExitsZero) {
  ServerProcess server({"--workers", "2", "--grace", "5"});
  v1::PlanRequest req = SlowPlanRequest();
  req.mutable_options()->set_time_budget(1.0);  // about a second each, then TIME_LIMIT_SAFE
  std::vector<grpc::Status> status(2);
  std::vector<v1::PlanResponse> resp(2);
  std::vector<std::thread> calls;
  for (int i = 0; i < 2; ++i) {
    calls.emplace_back([&, i] {
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
      status[i] = server.Stub()->Plan(&ctx, req, &resp[i]);
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = Clock::now();
  ::kill(server.pid(), SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // A new call after the signal is refused.
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::PlanResponse r;
    const grpc::Status st = server.Stub()->Plan(&ctx, PlanRequestFor(PillarsScene()), &r);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE) << st.error_message();
  }
  for (auto& t : calls) t.join();
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(status[i].ok()) << status[i].error_message();
    EXPECT_TRUE(resp[i].outcome() == v1::PlanResponse::TIME_LIMIT_SAFE ||
                resp[i].outcome() == v1::PlanResponse::NO_SAFE_TRAJECTORY);
  }
  const int code = server.Signal(0, std::chrono::seconds(6) - (Clock::now() - t0));
  EXPECT_EQ(code, 0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0 + 1.0);
  EXPECT_NE(server.Log().find("received SIGTERM"), std::string::npos);
}

// Calls longer than the grace period are cancelled when it ends; the exit is still 0 and prompt.
TEST(ShutdownTest, CallsPastTheGraceAreCancelled) {
  ServerProcess server({"--workers", "1", "--grace", "1"});
  grpc::Status status;
  std::thread call([&] {
    grpc::ClientContext ctx;
    v1::PlanResponse r;
    status = server.Stub()->Plan(&ctx, SlowPlanRequest(), &r);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = Clock::now();
  const int code = server.Signal(SIGINT, std::chrono::seconds(2));
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  call.join();
  EXPECT_EQ(code, 0);
  EXPECT_GE(elapsed, 0.9);
  EXPECT_LT(elapsed, 1.0 + 1.0);
  EXPECT_FALSE(status.ok());
}

}  // namespace
}  // namespace aquavis::testing

// gRPC connection limits on a real server: abusive keepalive pings get GOAWAY (the call ends,
// its worker is freed); an aged connection is replaced between calls and its in-flight call
// finishes within the grace (or is ended past it); a connection's concurrent streams are capped;
// a compressed request that inflates past the message limit is RESOURCE_EXHAUSTED with the
// server unharmed; a client that stops reading does not hold its worker, and a client killed
// mid-call has its call cancelled and its worker freed.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <future>
#include <set>
#include <thread>

#include "aquavis/convert/convert.h"
#include "server_process.h"

extern char** environ;

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;

grpc::Status Plan(std::shared_ptr<grpc::Channel> channel, const v1::PlanRequest& req,
                  double deadline_s = 120, bool gzip = false) {
  auto stub = v1::PlannerService::NewStub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int>(deadline_s * 1000)));
  if (gzip) ctx.set_compression_algorithm(GRPC_COMPRESS_GZIP);
  v1::PlanResponse resp;
  return stub->Plan(&ctx, req, &resp);
}

v1::PlanRequest SlowFor(double budget) {
  v1::PlanRequest r = SlowPlanRequest();
  r.mutable_options()->set_time_budget(budget);
  return r;
}

TEST(ConnectionLimitsTest, AbusivePingsGetGoawayAndTheCallsWorkerIsFreed) {
  ServerProcess server({"--workers", "1", "--min-ping-interval", "5"});
  grpc::ChannelArguments abusive;
  abusive.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 20);
  abusive.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 5000);
  abusive.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  abusive.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  abusive.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  const auto channel =
      grpc::CreateCustomChannel(server.address(), grpc::InsecureChannelCredentials(), abusive);
  const grpc::Status st = Plan(channel, SlowFor(8));
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE) << st.error_message();
  EXPECT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") == 0; }, 5));
  // A client within the policy is served in full.
  const grpc::Status ok = Plan(server.Channel(), SlowFor(1.5));
  EXPECT_TRUE(ok.ok()) << ok.error_message();
}

TEST(ConnectionLimitsTest, AnAgedConnectionIsReplacedBetweenCallsAndItsCallsFinishInTheGrace) {
  ServerProcess server(
      {"--workers", "1", "--max-connection-age", "1", "--max-connection-age-grace", "30"});
  const auto channel = server.Channel();
  // A call longer than the age: finished within the grace.
  const grpc::Status slow = Plan(channel, SlowFor(2.5));
  EXPECT_TRUE(slow.ok()) << slow.error_message();
  for (int i = 0; i < 6; ++i) {
    const grpc::Status st = Plan(channel, PlanRequestFor(OpenWaterScene()));
    EXPECT_TRUE(st.ok()) << i << ": " << st.error_message();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  // Distinct client ports in the request log: the connection was replaced.
  std::set<std::string> peers;
  std::istringstream log(server.Log());
  for (std::string line; std::getline(log, line);) {
    const auto at = line.find("\"peer\":\"");
    if (at != std::string::npos) peers.insert(line.substr(at + 8, line.find('"', at + 8) - at - 8));
  }
  EXPECT_GE(peers.size(), 2u);
}

TEST(ConnectionLimitsTest, PastTheGraceAnAgedConnectionsCallEndsAndFreesItsWorker) {
  ServerProcess server(
      {"--workers", "1", "--max-connection-age", "1", "--max-connection-age-grace", "1"});
  const grpc::Status st = Plan(server.Channel(), SlowFor(20));
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE) << st.error_message();
  EXPECT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") == 0; }, 10));
}

TEST(ConnectionLimitsTest, OneConnectionHasAtMostItsStreamCapOfCallsAtTheServer) {
  ServerProcess server({"--workers", "1", "--queue", "8", "--max-concurrent-streams", "2"});
  const auto channel = server.Channel();
  std::atomic<bool> done{false};
  double most = 0;
  std::thread sampler([&] {
    while (!done) {
      const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
      most = std::max(
          most, Metric(m, "aquavis_in_flight_requests") + Metric(m, "aquavis_queued_requests"));
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
  });
  std::vector<std::future<grpc::Status>> calls;
  for (int i = 0; i < 4; ++i) {
    calls.push_back(std::async(std::launch::async, [&] { return Plan(channel, SlowFor(1.0)); }));
  }
  for (auto& c : calls) {
    const grpc::Status st = c.get();
    EXPECT_TRUE(st.ok()) << st.error_message();
  }
  done = true;
  sampler.join();
  EXPECT_EQ(most, 2);  // 4 calls, 2 streams: the other two waited in the client
}

TEST(ConnectionLimitsTest, ACompressedRequestThatInflatesPastTheLimitIsRefused) {
  ServerProcess server({"--workers", "1", "--max-message-bytes", "4000000"});
  v1::PlanRequest big = PlanRequestFor(OpenWaterScene());
  // 6 MB of zeros: a few kB compressed, 6 MB inflated.
  big.mutable_scene()->mutable_obstacle_cloud()->set_xyz(std::string(6000000, '\0'));
  const grpc::Status st = Plan(server.Channel(), big, 60, /*gzip=*/true);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  const grpc::Status ok = Plan(server.Channel(), PlanRequestFor(OpenWaterScene()), 60, true);
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  EXPECT_EQ(MetricNow(server, "aquavis_in_flight_requests"), 0);
}

// The CLI as a separate client process, so that it can be stopped and killed.
pid_t SpawnCli(const ServerProcess& server, const v1::PlanRequest& req, const std::string& dir) {
  std::string json;
  google::protobuf::util::MessageToJsonString(req, &json);
  const std::string file = dir + "/request.json";
  std::ofstream(file) << json;
  std::vector<std::string> args = {
      AQUAVIS_CLI_BINARY, "plan", "--server", server.address(),      "--request", file,
      "--deadline",       "120",  "--out",    dir + "/response.json"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

std::string TempDir() {
  char dir[] = "/tmp/aquavis-clients-XXXXXX";
  return ::mkdtemp(dir);
}

TEST(ConnectionLimitsTest, AClientKilledMidCallHasItsCallCancelledAndItsWorkerFreed) {
  ServerProcess server({"--workers", "1"});
  const pid_t cli = SpawnCli(server, SlowFor(60), TempDir());
  ASSERT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") == 1; }, 60));
  ASSERT_EQ(::kill(cli, SIGKILL), 0);
  int st = 0;
  ::waitpid(cli, &st, 0);
  EXPECT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") == 0; }, 10));
  EXPECT_EQ(MetricNow(server, "aquavis_requests_total{code=\"CANCELLED\",method=\"Plan\"}"), 1);
  const grpc::Status next = Plan(server.Channel(), PlanRequestFor(OpenWaterScene()));
  EXPECT_TRUE(next.ok()) << next.error_message();
}

TEST(ConnectionLimitsTest, AClientThatStopsReadingDoesNotHoldItsWorker) {
  ServerProcess server({"--workers", "1"});
  const std::string dir = TempDir();
  const pid_t cli = SpawnCli(server, SlowFor(1.5), dir);
  ASSERT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") == 1; }, 60));
  ASSERT_EQ(::kill(cli, SIGSTOP), 0);  // reads nothing from now on
  // The answer is sent (into the connection's buffers) and the worker goes back to the pool.
  EXPECT_TRUE(WaitFor(
      [&] { return MetricNow(server, "aquavis_requests_total{code=\"OK\",method=\"Plan\"}") == 1; },
      30));
  EXPECT_EQ(MetricNow(server, "aquavis_in_flight_requests"), 0);
  const grpc::Status next = Plan(server.Channel(), PlanRequestFor(OpenWaterScene()));
  EXPECT_TRUE(next.ok()) << next.error_message();
  // Resumed, the client gets its answer intact.
  ASSERT_EQ(::kill(cli, SIGCONT), 0);
  int st = 0;
  ASSERT_EQ(::waitpid(cli, &st, 0), cli);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << st;
  EXPECT_TRUE(std::ifstream(dir + "/response.json").good());
}

}  // namespace
}  // namespace aquavis::testing

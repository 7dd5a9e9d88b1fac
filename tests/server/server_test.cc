// The real aquavis-server over loopback: a worker crash fails only its request; startup errors
// (a taken metrics port, bad flags) are clear.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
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

// ps and top show the workers by name, not as "exe" (they are spawned as /proc/self/exe).
TEST(ServerTest, WorkersAreNamedInTheProcessTable) {
  ServerProcess server({"--workers", "2"});
  const std::vector<pid_t> workers = server.Workers();
  ASSERT_EQ(workers.size(), 2u);
  std::set<std::string> titles;
  for (pid_t w : workers) {
    std::ifstream comm("/proc/" + std::to_string(w) + "/comm");
    std::string name;
    std::getline(comm, name);
    EXPECT_EQ(name, "aquavis-worker") << w;
    // The command line ps and top -c show: argv[0] alone, its other arguments blanked.
    std::ifstream cmdline("/proc/" + std::to_string(w) + "/cmdline");
    std::string args((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
    const std::string title = args.substr(0, args.find('\0'));
    EXPECT_EQ(args.find_first_not_of('\0', title.size()), std::string::npos) << w;
    titles.insert(title);
  }
  EXPECT_EQ(titles,
            (std::set<std::string>{"aquavis-server: worker 0", "aquavis-server: worker 1"}));
  std::ifstream front("/proc/" + std::to_string(server.pid()) + "/comm");
  std::string name;
  std::getline(front, name);
  EXPECT_EQ(name, "aquavis-server");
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

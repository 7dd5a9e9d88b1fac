// Randomized traffic with faults against a real server (2 workers, a short queue): valid and
// invalid plans, evaluations and extractions, client cancels and short deadlines from four
// threads while a worker is killed with SIGKILL; then clients killed mid-call; then SIGTERM with
// calls in flight. Afterwards every call had a terminal status of the kind it could have, the
// in-flight and queued gauges are 0, the request counters equal the calls made (less client
// cancels and deadlines that ended before their request arrived), and every
// trajectory reported safe passes the independent motion check (tests/property/motion_check.h).
//
// The draws are seeded from AQUAVIS_TEST_SEED or, without it, at random (the seed is printed):
// what is asserted holds for every seed.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <future>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/warm_starts.h"
#include "motion_check.h"
#include "server_process.h"

extern char** environ;

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;
using C = grpc::StatusCode;

enum class Kind { kPlan, kInvalid, kCancel, kDeadline, kEvaluate, kExtract };
constexpr int kThreads = 4, kCallsPerThread = 8;

struct Call {
  Kind kind;
  v1::PlanRequest plan;
  grpc::Status status;
  v1::PlanResponse response;
};

double RequestsCounted(const ServerProcess& server) {
  double n = 0;
  for (const auto& [k, v] : ParseMetrics(HttpGet(server.metrics_port(), "/metrics"))) {
    if (k.rfind("aquavis_requests_total{", 0) == 0) n += v;
  }
  return n;
}

v1::PlanRequest Slow(double budget) {
  v1::PlanRequest r = SlowPlanRequest();
  r.mutable_options()->set_time_budget(budget);
  return r;
}

void RunCall(const ServerProcess& server, std::mt19937& rng, Call* c) {
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  std::uniform_real_distribution<double> u(0, 1);
  double deadline = 120;
  if (c->kind == Kind::kDeadline) deadline = 0.2 + 0.8 * u(rng);
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int>(deadline * 1000)));
  switch (c->kind) {
    case Kind::kPlan:
      c->plan = PlanRequestFor(u(rng) < 0.5 ? OpenWaterScene() : PillarsScene(), u(rng) < 0.3);
      c->plan.mutable_options()->set_time_budget(0.3 + u(rng));
      c->status = stub->Plan(&ctx, c->plan, &c->response);
      break;
    case Kind::kInvalid:
      c->plan = PlanRequestFor(OpenWaterScene());
      c->plan.mutable_options()->set_states(2);
      c->status = stub->Plan(&ctx, c->plan, &c->response);
      break;
    case Kind::kCancel: {
      const int after = static_cast<int>(20 + 400 * u(rng));
      std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(after));
        ctx.TryCancel();
      });
      c->status = stub->Plan(&ctx, Slow(30), &c->response);
      canceller.join();
      break;
    }
    case Kind::kDeadline:
      c->status = stub->Plan(&ctx, Slow(30), &c->response);
      break;
    case Kind::kEvaluate: {
      const BuiltinScene s = PillarsScene();
      v1::EvaluateTrajectoryRequest req;
      convert::ToProto(s.scene, req.mutable_scene());
      for (const Pose& p : StraightLine(s.start, s.goal, 12))
        *req.add_trajectory() = convert::ToProto(p);
      v1::EvaluateTrajectoryResponse r;
      c->status = stub->EvaluateTrajectory(&ctx, req, &r);
      break;
    }
    case Kind::kExtract: {
      v1::ExtractObjectivesRequest req;
      req.mutable_features()->set_xyz(convert::EncodeCloud(PillarsScene().scene.feature_cloud));
      v1::ExtractObjectivesResponse r;
      c->status = stub->ExtractObjectives(&ctx, req, &r);
      break;
    }
  }
}

// The codes a call of this kind may end with under these faults (capacity refusals and a killed
// worker's INTERNAL for any; the kind's own outcome).
bool Expected(const Call& c) {
  const C code = c.status.error_code();
  if (code == C::RESOURCE_EXHAUSTED || code == C::INTERNAL) return true;
  switch (c.kind) {
    case Kind::kPlan:
    case Kind::kEvaluate:
    case Kind::kExtract:
      return code == C::OK;
    case Kind::kInvalid:
      return code == C::INVALID_ARGUMENT;
    case Kind::kCancel:
      return code == C::CANCELLED;
    case Kind::kDeadline:
      return code == C::DEADLINE_EXCEEDED;
  }
  return false;
}

// A reported-safe plan keeps d_safe - acceptance_tolerance along its whole motion.
void ExpectSafe(const Call& c) {
  const auto valid = convert::FromProto(c.plan, convert::Limits::Unlimited(60));
  ASSERT_TRUE(valid.ok()) << valid.status().message();
  const PlanRequest& req = valid->request();
  std::vector<Pose> traj;
  for (const v1::TimedPose& p : c.response.trajectory()) {
    Pose q;
    ASSERT_TRUE(convert::FromProto("trajectory", p.pose(), &q).ok());
    traj.push_back(q);
  }
  ASSERT_GE(traj.size(), 2u);
  const double required = req.robot.clearance - req.planner.acceptance_tolerance - 1e-6;
  const property::MotionCheck check =
      property::CheckMotion(traj, req.robot.body_size, required, property::Pieces(req.scene), 0.02);
  EXPECT_FALSE(check.violated) << "a reported-safe plan came within " << check.min_clearance
                               << " m of an obstacle (required " << required << ")";
}

pid_t SpawnCli(const ServerProcess& server, const std::string& dir) {
  std::string json;
  google::protobuf::util::MessageToJsonString(Slow(30), &json);
  std::ofstream(dir + "/slow.json") << json;
  std::vector<std::string> args = {
      AQUAVIS_CLI_BINARY, "plan",       "--server", server.address(), "--request",
      dir + "/slow.json", "--deadline", "120",      "--out",          dir + "/out.json"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

TEST(FaultTrafficTest, EveryCallEndsTheCountersAddUpAndNothingUnsafeIsReportedSafe) {
  const char* env = std::getenv("AQUAVIS_TEST_SEED");
  const unsigned seed =
      env != nullptr ? static_cast<unsigned>(std::atol(env)) : std::random_device{}();
  std::printf("fault traffic: seed %u (AQUAVIS_TEST_SEED=%u reproduces the draws)\n", seed, seed);
  ServerProcess server({"--workers", "2", "--queue", "4", "--grace", "30"});

  // Phase 1: mixed traffic from four threads, a worker killed while it runs.
  std::vector<std::vector<Call>> calls(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937 rng(seed + 977u * static_cast<unsigned>(t));
      std::uniform_int_distribution<int> kind(0, 5);
      for (int i = 0; i < kCallsPerThread; ++i) {
        calls[t].push_back(Call{static_cast<Kind>(kind(rng)), {}, {}, {}});
        RunCall(server, rng, &calls[t].back());
      }
    });
  }
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    const std::vector<pid_t> w = server.Workers();
    if (!w.empty()) ::kill(w[seed % w.size()], SIGKILL);
  });
  for (std::thread& t : threads) t.join();
  killer.join();
  // A client cancel or deadline can end a call before its request reaches the server; every
  // other call is counted by the server exactly once.
  int made = 0, safe_checked = 0, may_not_arrive = 0;
  for (const auto& list : calls) {
    for (const Call& c : list) {
      ++made;
      if (c.kind == Kind::kCancel || c.kind == Kind::kDeadline) ++may_not_arrive;
      EXPECT_TRUE(Expected(c)) << "kind " << static_cast<int>(c.kind) << " ended "
                               << c.status.error_code() << ": " << c.status.error_message();
      if (c.kind == Kind::kPlan && c.status.ok()) {
        ExpectSafe(c);
        ++safe_checked;
      }
    }
  }

  // Phase 2: two clients killed mid-call.
  char tmpl[] = "/tmp/aquavis-traffic-XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  for (int k = 0; k < 2; ++k) {
    const double before = MetricNow(server, "aquavis_received_bytes_total");
    const pid_t cli = SpawnCli(server, dir);
    ASSERT_TRUE(
        WaitFor([&] { return MetricNow(server, "aquavis_received_bytes_total") > before; }, 60));
    ::kill(cli, SIGKILL);
    int st = 0;
    ::waitpid(cli, &st, 0);
    ++made;
  }
  std::system(("rm -rf " + dir).c_str());

  // Every call answered: nothing running or waiting, one count per call.
  EXPECT_TRUE(WaitFor(
      [&] {
        return MetricNow(server, "aquavis_in_flight_requests") == 0 &&
               MetricNow(server, "aquavis_queued_requests") == 0 &&
               RequestsCounted(server) >= made - may_not_arrive;
      },
      30));
  EXPECT_LE(RequestsCounted(server), made);
  EXPECT_GE(RequestsCounted(server), made - may_not_arrive);
  std::printf("fault traffic: %d calls, %d reported-safe plans checked independently\n", made,
              safe_checked);

  // Phase 3: SIGTERM with calls in flight: each ends (finished in the grace), the server exits 0.
  std::vector<std::future<grpc::Status>> last;
  for (int i = 0; i < 2; ++i) {
    last.push_back(std::async(std::launch::async, [&] {
      auto stub = server.Stub();
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
      v1::PlanResponse r;
      return stub->Plan(&ctx, Slow(2), &r);
    }));
  }
  ASSERT_TRUE(WaitFor([&] { return MetricNow(server, "aquavis_in_flight_requests") >= 1; }, 60));
  EXPECT_EQ(server.Signal(SIGTERM, std::chrono::seconds(60)), 0);
  for (auto& f : last) {
    const grpc::Status st = f.get();
    EXPECT_TRUE(st.ok() || st.error_code() == C::UNAVAILABLE) << st.error_message();
  }
}

}  // namespace
}  // namespace aquavis::testing

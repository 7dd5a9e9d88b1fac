// The real aquavis-server over loopback: metrics, health, reflection, the build it says it is,
// promtool's lint of the exposition.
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

std::string LoadTrailer(const grpc::ClientContext& ctx) {
  const auto& trailers = ctx.GetServerTrailingMetadata();
  const auto it = trailers.find(v1::kLoadTrailer);
  return it == trailers.end() ? "none" : std::string(it->second.data(), it->second.size());
}

// Every answer says the server's load as it answered (v1::kLoadTrailer): ADMITTED (not counting
// the call itself) / CAPACITY (workers + queue) / WORKERS, answers and refusals alike.
TEST(ServerTest, EveryAnswerCarriesTheServersLoad) {
  ServerProcess server({"--workers", "1", "--queue", "2"});
  auto stub = server.Stub();
  v1::PlanRequest req = PlanRequestFor(PillarsScene());
  for (int states : {20, 1}) {  // an answer, then INVALID_ARGUMENT, alone
    req.mutable_options()->set_states(states);
    grpc::ClientContext ctx;
    v1::PlanResponse r;
    EXPECT_EQ(stub->Plan(&ctx, req, &r).ok(), states == 20);
    EXPECT_EQ(LoadTrailer(ctx), "0/3/1") << "states " << states;
  }
  // A slow plan holds the worker: the next call's answer counts it.
  std::thread slow([&] {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(3));
    v1::PlanResponse r;
    (void)stub->Plan(&ctx, SlowPlanRequest(), &r);  // its own trailer: none if the client's
                                                    // deadline fired first (a slow build)
  });
  std::string during = "none";
  for (int i = 0; i < 100 && during != "1/3/1"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    grpc::ClientContext ctx;
    v1::PlanResponse r;
    (void)stub->Plan(&ctx, req, &r);  // states 1: refused at once, never queued
    during = LoadTrailer(ctx);
  }
  slow.join();
  EXPECT_EQ(during, "1/3/1");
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

}  // namespace
}  // namespace aquavis::testing

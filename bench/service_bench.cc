// Service benchmarks against the real aquavis-server on loopback (results: docs/benchmarks.md).
//
//   service_bench [--sections overhead,stop,throughput,frontend] [--calls N]
//
// overhead:   ExtractObjectives and Plan with 10k, 100k and 1M-point feature clouds: the time the
//             client observes against the time the worker reports, so the difference is the cost
//             of the wire, the front end's validation and the hand-off to the worker process.
// stop:       a 200 ms deadline and a cancel at 200 ms on a long plan: when the client sees the
//             error and when the worker is free again (the in-flight gauge, polled every ms).
// throughput: the same mix of plans (Pillars, Shipwreck, clutter seeds) from 4 client threads
//             against a server with 1 and then 2 solver workers, side by side in one run.
#include <grpcpp/grpcpp.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/rng.h"
#include "aquavis/program/flag_table.h"
#include "server_process.h"

namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;
using aquavis::testing::ServerProcess;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// A feature cloud of `n` points in 0.05 m-spaced patches (dense clusters) far from the route.
aquavis::PointCloud Patches(std::size_t n) {
  aquavis::PointCloud c;
  c.reserve(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  // Sparse enough that DBSCAN's work stays small next to the transfer being measured.
  std::uniform_real_distribution<float> box(0.0f, 200.0f);
  for (std::size_t i = 0; i < n; ++i) c.emplace_back(box(rng), 20.0f + box(rng), box(rng) - 100);
  (void)u;
  return c;
}

void Overhead(int calls) {
  std::printf(
      "\n## Round-trip overhead (1 worker, loopback; medians of %d calls)\n\n"
      "| method | points | request MB | client ms | worker ms | overhead ms |\n"
      "|---|---:|---:|---:|---:|---:|\n",
      calls);
  ServerProcess server({"--workers", "1", "--max-points", "4000000"});
  auto stub = server.Stub();
  for (std::size_t n : {10000u, 100000u, 1000000u}) {
    const std::string xyz = aquavis::convert::EncodeCloud(Patches(n));
    for (const char* method : {"ExtractObjectives", "Plan"}) {
      std::vector<double> client, worker;
      double mb = 0;
      for (int i = 0; i < calls; ++i) {
        grpc::ClientContext ctx;
        ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
        const auto t0 = Clock::now();
        bool ok;
        double w;
        if (std::strcmp(method, "Plan") == 0) {
          v1::PlanRequest req = aquavis::testing::PlanRequestFor(aquavis::OpenWaterScene());
          req.mutable_scene()->clear_obstacle_cloud();
          req.mutable_scene()->mutable_feature_cloud()->set_xyz(xyz);
          mb = req.ByteSizeLong() / 1e6;
          v1::PlanResponse resp;
          ok = stub->Plan(&ctx, req, &resp).ok();
          w = resp.timings().total();
        } else {
          v1::ExtractObjectivesRequest req;
          req.mutable_features()->set_xyz(xyz);
          mb = req.ByteSizeLong() / 1e6;
          v1::ExtractObjectivesResponse resp;
          ok = stub->ExtractObjectives(&ctx, req, &resp).ok();
          w = resp.seconds();
        }
        const double c = std::chrono::duration<double>(Clock::now() - t0).count();
        if (!ok) {
          std::printf("call failed\n");
          return;
        }
        client.push_back(c * 1e3);
        worker.push_back(w * 1e3);
      }
      std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f |\n", method, n, mb, Median(client),
                  Median(worker), Median(client) - Median(worker));
      std::fflush(stdout);
    }
  }
}

double PlansPerSecond(int workers, int calls, int threads) {
  ServerProcess server({"--workers", std::to_string(workers), "--queue", "64"});
  std::vector<v1::PlanRequest> mix;
  for (const char* s : {"pillars", "shipwreck", "clutter:1", "clutter:3", "clutter:5"}) {
    mix.push_back(aquavis::testing::PlanRequestFor(*aquavis::MakeBuiltinScene(s)));
  }
  std::atomic<int> next{0}, failed{0};
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      auto stub = server.Stub();
      for (int i; (i = next++) < calls;) {
        grpc::ClientContext ctx;
        v1::PlanResponse resp;
        if (!stub->Plan(&ctx, mix[i % mix.size()], &resp).ok()) ++failed;
      }
    });
  }
  for (auto& t : pool) t.join();
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (failed > 0) std::printf("(%d calls failed)\n", failed.load());
  return calls / s;
}

// Seconds until the in-flight gauge reads 0, polled every millisecond.
double UntilIdle(const ServerProcess& s) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < 10) {
    const auto m =
        aquavis::testing::ParseMetrics(aquavis::testing::HttpGet(s.metrics_port(), "/metrics"));
    if (m.count("aquavis_in_flight_requests") &&
        aquavis::testing::Metric(m, "aquavis_in_flight_requests") == 0) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// How fast a deadline or a cancel stops a long solve and frees its worker.
void StopLatency(int calls) {
  std::printf(
      "\n## Stop latency (a long plan, 1 worker; medians of %d)\n\n"
      "| stop | client sees the error after ms | worker free after the stop, ms |\n"
      "|---|---:|---:|\n",
      calls);
  ServerProcess server({"--workers", "1"});
  auto stub = server.Stub();
  const v1::PlanRequest slow = aquavis::testing::SlowPlanRequest();
  for (const char* kind : {"200 ms deadline", "cancel at 200 ms"}) {
    std::vector<double> seen, freed;
    for (int i = 0; i < calls; ++i) {
      grpc::ClientContext ctx;
      const bool deadline = kind[0] == '2';
      if (deadline)
        ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(200));
      std::thread canceller([&] {
        if (deadline) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        ctx.TryCancel();
      });
      v1::PlanResponse resp;
      const auto t0 = Clock::now();
      stub->Plan(&ctx, slow, &resp);
      seen.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e3);
      canceller.join();
      // The stop happened at 200 ms (the deadline, or the cancel): time from then to idle.
      UntilIdle(server);
      freed.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e3 - 200);
    }
    std::printf("| %s | %.1f | %.1f |\n", kind, Median(seen), Median(freed));
    std::fflush(stdout);
  }
}

void Throughput(int calls) {
  std::printf(
      "\n## Throughput (%d plans: Pillars, Shipwreck, clutter 1/3/5 in turn; 4 client threads)\n\n"
      "| workers | plans/s | ratio |\n|---:|---:|---:|\n",
      calls);
  const double one = PlansPerSecond(1, calls, 4);
  std::printf("| 1 | %.1f | 1.00 |\n", one);
  std::fflush(stdout);
  const double two = PlansPerSecond(2, calls, 4);
  std::printf("| 2 | %.1f | %.2f |\n", two, two / one);
}

// The front end's cost on one request of `points` obstacle points (uniform in a 20 m cube): the
// parse alone (what a front end that checked only byte lengths, the point limit and the budget
// would pay: those read sizes, not points) against the parse and the full conversion
// (FromProto, which the front end runs). Medians of `runs`, in one process, side by side.
void FrontEnd(int runs) {
  // As the server's main() does: cloud-sized buffers stay in the heap and are reused.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  std::printf(
      "\n## The front end's cost per Plan request (medians of %d)\n\n"
      "| points | request MB | parse ms | parse + full conversion ms |\n"
      "|---:|---:|---:|---:|\n",
      runs);
  for (const std::size_t points : {std::size_t(100000), std::size_t(1000000)}) {
    aquavis::Scene scene;
    aquavis::Rng rng(7);
    for (std::size_t i = 0; i < points; ++i) {
      scene.obstacle_cloud.emplace_back(float(rng.Uniform(-10, 10)), float(rng.Uniform(5, 25)),
                                        float(rng.Uniform(-10, 10)));
    }
    const std::string bytes =
        aquavis::convert::ToPlanRequest(aquavis::Pose(), {5, 0, 0}, scene).SerializeAsString();
    std::vector<double> parse, full;
    for (int r = 0; r < runs; ++r) {
      for (int k = 0; k < 2; ++k) {
        const int mode = (k + r) % 2;  // each first in turn
        const auto t0 = std::chrono::steady_clock::now();
        v1::PlanRequest msg;
        if (!msg.ParseFromString(bytes)) std::abort();
        bool ok = true;
        if (mode == 1) ok = aquavis::convert::FromProto(msg, {}).ok();
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        if (!ok) std::abort();
        (mode == 0 ? parse : full).push_back(ms);
      }
    }
    const auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("| %zu | %.1f | %.2f | %.2f |\n", points, double(bytes.size()) / 1e6, median(parse),
                median(full));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections = {"overhead", "stop", "throughput"};
  int calls = 0;
  aquavis::program::FlagTable t(
      "service_bench",
      "The service end to end against real servers on loopback: "
      "overhead per call, stop latency, throughput with 1 and 2 workers.");
  t.List("--sections", &sections, {"overhead", "stop", "throughput", "frontend"}, "LIST",
         "what to measure (frontend: the front end's parse and checks, not in the default)");
  t.Int("--calls", &calls, 0, 1000000, "N",
        "calls per measurement (0: 5 for overhead and stop, 100 for throughput)");
  t.ExitCode(0, "the tables were printed");
  t.ParseOrExit(argc, argv);
  auto has = [&](const char* s) {
    return std::find(sections.begin(), sections.end(), s) != sections.end();
  };
  if (has("overhead")) Overhead(calls > 0 ? calls : 5);
  if (has("stop")) StopLatency(calls > 0 ? calls : 5);
  if (has("throughput")) Throughput(calls > 0 ? calls : 100);
  if (has("frontend")) FrontEnd(calls > 0 ? calls : 9);
  return 0;
}

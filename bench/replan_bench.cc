// Replanning over one map at sensor rate (issue 29; results: docs/benchmarks.md, "A map sent
// once"), against the real aquavis-server on loopback through the C++ client library.
//
//   replan_bench [--sections series,stages] [--side N] [--calls N] [--workers N]
//
// series: a reef-like seabed of side x side points at 5 cm (--side 1000: 1M points, 12 MB),
//         20 replans, the map growing by one lidar frame (a 20k-point patch ahead) each call,
//         sent three ways side by side: by value, by digest (as ReplanningSession sends a changed
//         map: the bytes with the digest, so the server keeps it) and by delta (the frame as
//         added points to the last map; the bytes only on NOT_FOUND).
//         Per call: bytes sent, the worker's time, the client's wall time.
// stages: one plan over the whole map, its round trip cut into stages: the client's packing and
//         serialization, the call by value against the worker's time, by digest against the
//         worker's time (the wire, the front end, the hand-off and the parse), medians.
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aquavis/client/client.h"
#include "aquavis/digest/sha256.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/v1/eigen_conversions.h"
#include "server_process.h"

namespace {

namespace v1 = aquavis::v1;
using Clock = std::chrono::steady_clock;
using aquavis::testing::ServerProcess;

double Ms(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// The reef: a seabed z = h(x, y) (ridges and mounds, a few metres of relief), sampled on a 5 cm
// grid from x0, y in [0, side * 0.05).
float Height(float x, float y) {
  return 0.6f * std::sin(0.35f * x) * std::cos(0.22f * y) +
         1.2f * std::exp(-0.05f * ((x - 20) * (x - 20) + (y - 25) * (y - 25))) - 4.0f;
}

std::vector<Eigen::Vector3f> Seabed(int nx, int ny, float x0) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<std::size_t>(nx) * ny);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const float x = x0 + 0.05f * i, y = 0.05f * j;
      out.emplace_back(x, y, Height(x, y));
    }
  }
  return out;
}

// A plan along the reef at height z (the series: -1.5, within a metre of the mound's top).
v1::PlanRequest Base(float length, float width, double z = -1.5) {
  v1::PlanRequest req;
  *req.mutable_start() =
      v1::ToProto(Eigen::Vector3d(1, width / 2, z), Eigen::Quaterniond::Identity());
  *req.mutable_goal() = v1::ToProto(Eigen::Vector3d(std::min(12.0f, length - 1), width / 2, z));
  req.mutable_options()->set_states(20);
  req.mutable_options()->set_time_budget(5);
  return req;
}

struct Row {
  double bytes = 0, worker = 0, wall = 0;
  bool ok = false;
  std::string resent;
};

const char* const kForms[] = {"by value", "by digest", "by delta"};

// One call of the series in one form (0 by value, 1 by digest, 2 by delta on *base_digest).
Row OneCall(aquavis::client::Client* client, int form, const v1::PlanRequest& base,
            const std::vector<Eigen::Vector3f>& map, const std::vector<Eigen::Vector3f>& patch,
            std::string* base_digest) {
  v1::PlanRequest req = base;
  v1::PlanResponse resp;
  aquavis::client::CallInfo info;
  Row r;
  const auto t0 = Clock::now();
  grpc::Status status;
  if (form == 0) {
    req.mutable_scene()->mutable_obstacle_cloud()->set_xyz(v1::PackCloud(map));
    r.bytes = req.ByteSizeLong();
    status = client->Plan(req, &resp, 60.0, &info);
  } else {
    // The client hashes a changed map once; that is part of its wall time.
    const auto cloud = aquavis::client::DigestedCloud::FromPoints(map);
    if (form == 2 && !base_digest->empty()) {
      auto* d = req.mutable_scene()->mutable_obstacle_cloud_delta();
      d->set_base_digest(*base_digest);
      d->mutable_added()->set_xyz(v1::PackCloud(patch));
    }
    // By digest as ReplanningSession sends a map that changed: the bytes with the digest at
    // once (by reference only, it would cost a NOT_FOUND round trip every call).
    status = client->Plan(req, {cloud, nullptr, form == 1}, &resp, 60.0, &info);
    v1::PlanRequest sent = req;
    sent.mutable_scene()->set_obstacle_cloud_digest(cloud->digest());
    r.bytes = sent.ByteSizeLong() + (form == 1 || !info.resent.empty() ? cloud->xyz().size() : 0);
    if (form == 2) *base_digest = cloud->digest();
  }
  r.ok = status.ok();
  if (!r.ok) std::printf("(%s: %s)\n", kForms[form], status.error_message().c_str());
  r.wall = Ms(t0);
  r.worker = resp.timings().total() * 1e3;
  r.resent = info.resent;
  return r;
}

void Summary(const std::vector<std::vector<Row>>& rows) {
  std::printf(
      "\n| form | calls ok | median bytes | median worker ms | median wall ms | "
      "median overhead ms |\n|---|---:|---:|---:|---:|---:|\n");
  for (int form = 0; form < 3; ++form) {
    std::vector<double> b, w, c, d;
    int ok = 0;
    for (const Row& r : rows[form]) {
      ok += r.ok;
      b.push_back(r.bytes);
      w.push_back(r.worker);
      c.push_back(r.wall);
      d.push_back(r.wall - r.worker);
    }
    std::printf("| %s | %d/%zu | %.0f | %.1f | %.1f | %.1f |\n", kForms[form], ok,
                rows[form].size(), Median(b), Median(w), Median(c), Median(d));
  }
}

void Series(int side, int calls, int workers) {
  const int frame = 100;  // a 100 x 200 point patch (5 m x 10 m) per lidar frame
  std::vector<Eigen::Vector3f> map = Seabed(side, side, 0);
  const float width = 0.05f * side;
  std::printf(
      "\n## Replan series: %zu-point map (%.1f MB), %d calls, a %d-point frame a call, "
      "%d worker(s)\n\n| call | form | bytes sent | worker ms | wall ms | resent |\n"
      "|---:|---|---:|---:|---:|---|\n",
      map.size(), map.size() * 12 / 1e6, calls, frame * 200, workers);
  ServerProcess server({"--workers", std::to_string(workers), "--max-points", "8000000",
                        "--max-voxels", "8000000", "--max-message-bytes", "268435456"});
  grpc::Status st;
  aquavis::client::ClientOptions o;
  o.servers = {server.address()};
  o.max_message_bytes = 256 << 20;
  auto client = aquavis::client::Client::Create(o, &st);
  std::vector<std::vector<Row>> rows(3);
  std::string base_digest;
  for (int call = 0; call < calls; ++call) {
    // The frame seen this call: a patch beyond the map's far edge, so that the map grows.
    std::vector<Eigen::Vector3f> patch;
    for (const Eigen::Vector3f& p : Seabed(frame, 200, 0.05f * side + 5.0f * call)) {
      patch.emplace_back(p.x(), p.y() + 0.4f * width, p.z());
    }
    map.insert(map.end(), patch.begin(), patch.end());
    const v1::PlanRequest base = Base(0.05f * side, width);
    for (int form = 0; form < 3; ++form) {
      const Row r = OneCall(client.get(), form, base, map, patch, &base_digest);
      rows[form].push_back(r);
      std::printf("| %d | %s | %.0f | %.1f | %.1f | %s |\n", call + 1, kForms[form], r.bytes,
                  r.worker, r.wall, r.resent.c_str());
      std::fflush(stdout);
    }
  }
  Summary(rows);
}

void Stages(int side, int calls, double z, bool aquanav) {
  const std::vector<Eigen::Vector3f> map = Seabed(side, side, 0);
  ServerProcess server({"--workers", "1", "--max-points", "8000000", "--max-voxels", "8000000",
                        "--max-message-bytes", "268435456"});
  grpc::Status st;
  aquavis::client::ClientOptions o;
  o.servers = {server.address()};
  o.max_message_bytes = 256 << 20;
  auto client = aquavis::client::Client::Create(o, &st);
  v1::PlanRequest base = Base(0.05f * side, 0.05f * side, z);
  base.mutable_options()->set_aquanav_mode(aquanav);
  std::vector<double> pack, serialize, hash, value_wall, value_worker, digest_wall, digest_worker;
  std::vector<double> index, warm_start, optimization, evaluation;
  const auto cloud = aquavis::client::DigestedCloud::FromPoints(map);
  v1::PlanResponse warm;
  (void)client->Plan(base, {cloud, nullptr}, &warm, 60.0);  // the cloud now held
  for (int i = 0; i < calls; ++i) {
    auto t0 = Clock::now();
    std::string xyz = v1::PackCloud(map);
    pack.push_back(Ms(t0));
    t0 = Clock::now();
    (void)aquavis::digest::Sha256Bytes(xyz);
    hash.push_back(Ms(t0));
    v1::PlanRequest req = base;
    req.mutable_scene()->mutable_obstacle_cloud()->set_xyz(std::move(xyz));
    t0 = Clock::now();
    (void)req.SerializeAsString();
    serialize.push_back(Ms(t0));
    v1::PlanResponse resp;
    t0 = Clock::now();
    (void)client->Plan(req, &resp, 60.0);
    value_wall.push_back(Ms(t0));
    value_worker.push_back(resp.timings().total() * 1e3);
    t0 = Clock::now();
    (void)client->Plan(base, {cloud, nullptr}, &resp, 60.0);
    digest_wall.push_back(Ms(t0));
    digest_worker.push_back(resp.timings().total() * 1e3);
    index.push_back(resp.timings().objectives() * 1e3);
    warm_start.push_back(resp.timings().warm_start() * 1e3);
    optimization.push_back(resp.timings().optimization() * 1e3);
    evaluation.push_back(resp.timings().evaluation() * 1e3);
  }
  std::printf(
      "\n## Round-trip stages: %zu points (%.1f MB), 1 worker, medians of %d calls; %s plan at "
      "z = %.1f m\n\n| stage | ms |\n|---|---:|\n",
      map.size(), map.size() * 12 / 1e6, calls, aquanav ? "an AquaNav" : "an AquaVis", z);
  std::printf("| client: pack the points | %.1f |\n", Median(pack));
  std::printf("| client: SHA-256 of the bytes (once per map change) | %.1f |\n", Median(hash));
  std::printf("| client: serialize the request | %.1f |\n", Median(serialize));
  std::printf("| by value: wall | %.1f |\n| by value: worker | %.1f |\n", Median(value_wall),
              Median(value_worker));
  std::printf("| by value: overhead (wire, front end, hand-off, parse) | %.1f |\n",
              Median(value_wall) - Median(value_worker));
  std::printf("| by digest: wall | %.1f |\n| by digest: worker | %.1f |\n", Median(digest_wall),
              Median(digest_worker));
  std::printf("| by digest: overhead | %.1f |\n", Median(digest_wall) - Median(digest_worker));
  std::printf("| by digest, worker: collision index and objectives | %.1f |\n", Median(index));
  std::printf("| by digest, worker: warm start | %.1f |\n", Median(warm_start));
  std::printf("| by digest, worker: optimization | %.1f |\n", Median(optimization));
  std::printf("| by digest, worker: evaluation | %.1f |\n", Median(evaluation));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections = {"series", "stages"};
  int side = 1000, calls = 20, workers = 1;
  aquavis::program::FlagTable t("replan_bench",
                                "Replanning over one map: by value, by digest, by delta; the "
                                "round trip's stages at 1M points.");
  t.List("--sections", &sections, {"series", "stages"}, "LIST", "what to measure");
  t.Int("--side", &side, 10, 3000, "N", "the seabed is N x N points at 5 cm (1000: 1M)");
  t.Int("--calls", &calls, 1, 1000, "N", "replans in the series, calls per stage");
  t.Int("--workers", &workers, 1, 16, "N", "solver workers of the series' server");
  t.ExitCode(0, "the tables were printed");
  t.ParseOrExit(argc, argv);
  auto has = [&](const char* s) {
    return std::find(sections.begin(), sections.end(), s) != sections.end();
  };
  if (has("series")) Series(side, calls, workers);
  if (has("stages")) {
    Stages(side, std::max(3, calls / 4), -1.5, false);  // the series' plan
    Stages(side, std::max(3, calls / 4), 0.0, true);    // a transit 2 m above the reef's top
  }
  return 0;
}

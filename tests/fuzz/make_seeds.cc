// Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/seed-*): requests made
// from the built-in scenes for request_fuzz, framed worker messages for framing_fuzz, and
// pseudo-random bytes (fixed seeds) for the structured targets. The seeds are committed; this
// program documents how they were made: make_seeds DIR.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/warm_starts.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "worker.pb.h"

namespace {

namespace fs = std::filesystem;
namespace v1 = aquavis::v1;

constexpr std::size_t kMaxSeedBytes = 48 * 1024;

void Write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  if (bytes.size() > kMaxSeedBytes) return;  // seeds stay small; the fuzzer grows them
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

// Every third point, so that a scene's clouds fit the seed size.
void Thin(v1::PointCloud* cloud, std::size_t keep_every) {
  const std::string& xyz = cloud->xyz();
  std::string out;
  for (std::size_t i = 0; i + 12 <= xyz.size(); i += 12 * keep_every) out += xyz.substr(i, 12);
  cloud->set_xyz(out);
}

// "dense_clutter:1" -> "dense_clutter-1": file names without shell or make specials.
std::string FileName(std::string name) {
  for (char& c : name) {
    if (c == ':') c = '-';
  }
  return name;
}

void RequestSeeds(const fs::path& dir) {
  for (const std::string& name : aquavis::BuiltinSceneNames()) {
    const auto scene = aquavis::MakeBuiltinScene(name);
    v1::PlanRequest plan = aquavis::convert::ToPlanRequest(*scene);
    Thin(plan.mutable_scene()->mutable_obstacle_cloud(), 8);
    Thin(plan.mutable_scene()->mutable_feature_cloud(), 8);
    const std::string file = FileName(name);
    Write(dir, "seed-plan-" + file, std::string(1, '\0') + plan.SerializeAsString());

    v1::ExtractObjectivesRequest extract;
    *extract.mutable_features() = plan.scene().feature_cloud();
    Write(dir, "seed-extract-" + file, std::string(1, '\1') + extract.SerializeAsString());

    v1::EvaluateTrajectoryRequest eval;
    *eval.mutable_scene() = plan.scene();
    eval.mutable_scene()->clear_feature_cloud();
    for (const aquavis::Pose& p : aquavis::StraightLine(scene->start, scene->goal, 8)) {
      *eval.add_trajectory() = aquavis::convert::ToProto(p);
    }
    *eval.add_objectives() = aquavis::convert::ToProto(scene->goal);
    Write(dir, "seed-evaluate-" + file, std::string(1, '\2') + eval.SerializeAsString());

    // Where the sensor looked (Scene.observations): the cloud seen from the start, a free point.
    const std::size_t points = plan.scene().obstacle_cloud().xyz().size() / 12;
    if (points == 0) continue;
    v1::Observations obs;
    v1::SensorScan* scan = obs.add_scans();
    *scan->mutable_origin() = aquavis::convert::ToProto(scene->start.position);
    scan->set_point_count(points);
    aquavis::Scene free_water;
    free_water.obstacle_cloud = {scene->start.position.cast<float>()};
    v1::Scene packed;
    aquavis::convert::ToProto(free_water, &packed);
    *obs.mutable_free_points() = packed.obstacle_cloud();
    *plan.mutable_scene()->mutable_observations() = obs;
    *eval.mutable_scene()->mutable_observations() = obs;
    Write(dir, "seed-plan-observed-" + file, std::string(1, '\0') + plan.SerializeAsString());
    Write(dir, "seed-evaluate-observed-" + file, std::string(1, '\2') + eval.SerializeAsString());
  }
}

std::string Frame(const google::protobuf::MessageLite& m) {
  const std::string bytes = m.SerializeAsString();
  const auto n = static_cast<std::uint32_t>(bytes.size());
  std::string out(4, '\0');
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((n >> (8 * i)) & 0xff);
  return out + bytes;
}

void FramingSeeds(const fs::path& dir) {
  aquavis::worker::WorkerRequest job;
  job.set_id(7);
  job.set_method(aquavis::worker::WorkerRequest::PLAN);
  job.set_request(aquavis::convert::ToPlanRequest(aquavis::OpenWaterScene()).SerializeAsString());
  job.set_time_budget(2);
  job.set_stop_at_ns(123456789);
  aquavis::worker::WorkerRequest cancel;
  cancel.set_id(7);
  cancel.set_cancel(true);
  aquavis::worker::WorkerReply reply;
  reply.set_id(7);
  reply.set_code(4);
  reply.set_message("options.states: must be in [3, 1000], got 2");
  reply.set_outcome("CONVERGED");
  Write(dir, "seed-job-then-cancel", Frame(job) + Frame(cancel));
  Write(dir, "seed-reply", Frame(reply));
  Write(dir, "seed-truncated", Frame(job).substr(0, 40));
  Write(dir, "seed-huge-length", std::string("\xff\xff\xff\x7f", 4) + "abc");
}

void RandomSeeds(const fs::path& dir, std::uint32_t seed) {
  std::mt19937 rng(seed);
  for (int i = 0; i < 8; ++i) {
    std::string bytes(64u << (i % 5), '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    Write(dir, "seed-random-" + std::to_string(i), bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  RequestSeeds(root / "request_fuzz");
  FramingSeeds(root / "framing_fuzz");
  RandomSeeds(root / "collision_world_fuzz", 11);
  RandomSeeds(root / "dbscan_fuzz", 12);
  std::printf("seeds written under %s\n", root.c_str());
  return 0;
}

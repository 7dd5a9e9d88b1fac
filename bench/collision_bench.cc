// Swept-hull distance query time against voxel scenes of 100, 10k and 100k voxels (Google
// Benchmark). Compares, on the same scene and the same query:
//   Indexed/Reach1m   CollisionWorld::SweptDistance, every obstacle within 1 m (what an optimizer
//                     asks for: all contacts near the segment)
//   Indexed/Nearest   CollisionWorld::SweptDistance, nearest obstacle wherever it is
//   BruteForce        every voxel through the narrowphase (the reference)
//   OcTree            the alternative representation: the same voxels in an fcl::OcTree, FCL's
//                     hull-vs-octree distance (nearest only: no signed distance, no identity)
//
//   collision_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <map>
#include <memory>

#include "aquavis/planner/collision_world.h"
#include "aquavis/program/flag_table.h"

namespace {

using aquavis::CollisionWorld;
using aquavis::Pose;

const Eigen::Vector3d kBody(0.65, 0.45, 0.13);
constexpr double kVoxel = 0.1;

// A square sea floor of `voxels` cells (edge 0.1 m) with a 2x2 m boulder field in its middle.
aquavis::Scene FloorScene(int voxels) {
  aquavis::Scene s;
  s.voxel_size = kVoxel;
  const int side = int(std::lround(std::sqrt(double(voxels))));
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      s.obstacle_cloud.emplace_back(float((i + 0.5) * kVoxel), float((j + 0.5) * kVoxel), 0.05f);
    }
  }
  return s;
}

struct Fixture {
  explicit Fixture(int voxels)
      : scene(FloorScene(voxels)), world(std::move(CollisionWorld::Create(scene)).value()) {
    const double mid = 0.5 * std::sqrt(double(voxels)) * kVoxel;
    a = Pose::FromXyzRpy(mid - 0.2, mid, 0.8, 0.0, 0.0, 0.0);
    b = Pose::FromXyzRpy(mid + 0.2, mid + 0.05, 0.75, 0.3, 0.05, 0.1);
    auto tree = std::make_shared<octomap::OcTree>(kVoxel);
    for (const auto& p : scene.obstacle_cloud)
      tree->updateNode(octomap::point3d(p.x(), p.y(), p.z()), true);
    octree = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(tree));
    auto verts = std::make_shared<std::vector<Eigen::Vector3d>>();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c(k & 1 ? 0.325 : -0.325, k & 2 ? 0.225 : -0.225,
                              k & 4 ? 0.065 : -0.065);
      verts->push_back(a.ToWorld(c));
      verts->push_back(b.ToWorld(c));
    }
    hull = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Convexd>(verts, 0, std::make_shared<std::vector<int>>(), false));
  }
  aquavis::Scene scene;
  CollisionWorld world;
  Pose a, b;
  std::unique_ptr<fcl::CollisionObjectd> octree, hull;
};

Fixture& Get(int voxels) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[voxels];
  if (!f) f = std::make_unique<Fixture>(voxels);
  return *f;
}

void BM_IndexedReach1m(benchmark::State& st) {
  Fixture& f = Get(int(st.range(0)));
  aquavis::DistanceQuery q;
  q.reach = 1.0;
  q.all_within_reach = true;
  std::size_t tests = 0;
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores)
    auto r = f.world.SweptDistance(kBody, f.a, f.b, q);
    tests = r.narrowphase_tests;
    benchmark::DoNotOptimize(r);
  }
  st.counters["narrowphase"] = double(tests);
}

void BM_IndexedNearest(benchmark::State& st) {
  Fixture& f = Get(int(st.range(0)));
  double d = 0;
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores)
    auto r = f.world.SweptDistance(kBody, f.a, f.b);
    d = r.min_distance();
    benchmark::DoNotOptimize(r);
  }
  st.counters["distance_m"] = d;
}

void BM_BruteForce(benchmark::State& st) {
  Fixture& f = Get(int(st.range(0)));
  double d = 0;
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores)
    auto r = f.world.SweptDistanceBruteForce(kBody, f.a, f.b);
    d = r.min_distance();
    benchmark::DoNotOptimize(r);
  }
  st.counters["distance_m"] = d;
}

void BM_OcTree(benchmark::State& st) {
  Fixture& f = Get(int(st.range(0)));
  double d = 0;
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores)
    fcl::DistanceRequestd req;
    req.enable_nearest_points = true;
    req.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd res;
    fcl::distance(f.hull.get(), f.octree.get(), req, res);
    d = res.min_distance;
    benchmark::DoNotOptimize(res);
  }
  st.counters["distance_m"] = d;
}

BENCHMARK(BM_IndexedReach1m)->Arg(100)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IndexedNearest)->Arg(100)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BruteForce)->Arg(100)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OcTree)->Arg(100)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace

// Google Benchmark's own flags, passed through: the table names them, so that --help lists them
// and a typo is caught here rather than ignored.
int main(int argc, char** argv) {
  aquavis::program::FlagTable t(
      "collision_bench",
      "Swept-segment distance queries: the planner's index beside brute "
      "force and FCL's octree, at 100 to 100k points (Google Benchmark).");
  std::vector<std::string> passed = {argv[0]};
  for (const char* name : {"--benchmark_filter", "--benchmark_repetitions", "--benchmark_min_time",
                           "--benchmark_format", "--benchmark_out", "--benchmark_out_format"}) {
    t.Custom(name, "VALUE", "", "Google Benchmark's flag of this name",
             [&passed, name](const std::string& v) {
               passed.push_back(std::string(name) + "=" + v);
               return std::string();
             });
  }
  t.ExitCode(0, "the benchmarks ran");
  t.ParseOrExit(argc, argv);
  std::vector<char*> args;
  args.reserve(passed.size());
  for (std::string& a : passed) args.push_back(a.data());
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Clouds at real scale (docs/benchmarks.md, "Clouds"): the hard scenes of hard_scenes.h planned as
// primitives and as their surfaces sampled every 5 cm (voxel 0.1 and 0.05 m), both modes, with
// plan time p50/p95/max and each stage; the cloud index's build time and plan time over cloud
// sizes from 10k to 1M points; merged boxes against one box per voxel side by side.
//
//   cloud_bench [--runs 30] [--sections scenes,sizes,representation,odd,map,unknown,broadphase]
//               [--scenes a,b,...]
// (default sections: scenes, sizes, representation)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/motion_clearance.h"
#include "aquavis/planner/observed_space.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/scenes/degraded_maps.h"
#include "aquavis/scenes/hard_scenes.h"
#include "bench_util.h"

namespace {

using namespace aquavis;
using bench::Summarize;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a) {
  return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
}

struct Row {
  std::vector<double> total, objectives, warm, opt, eval;
  int safe = 0, runs = 0, iterations = 0;
  double m = 0, clearance = 0;
  std::string outcome;
};

Row Measure(const BuiltinScene& s, bool aquanav, int runs) {
  Row row;
  PlanRequest req = bench::Request(s);
  req.aquanav_mode = aquanav;
  for (int r = 0; r < runs; ++r) {
    const PlanResult p = Planner::Plan(req);
    row.total.push_back(p.timings.total * 1e3);
    row.objectives.push_back(p.timings.objectives * 1e3);
    row.warm.push_back(p.timings.warm_start * 1e3);
    row.opt.push_back(p.timings.optimization * 1e3);
    row.eval.push_back(p.timings.evaluation * 1e3);
    row.safe += IsSafe(p.outcome);
    ++row.runs;
    row.iterations = p.iterations;
    row.m = p.metrics.m;
    row.clearance = p.metrics.min_segment_clearance;
    row.outcome = ToString(p.outcome);
  }
  return row;
}

void Scenes(int runs, const std::vector<std::string>& names) {
  std::printf(
      "\n## Hard scenes, primitives and clouds (n = 30 states, 15 objectives, %d runs each, one "
      "core)\n\n| scene | form | points | boxes | mode | p50 ms | p95 ms | max ms | objectives "
      "| warm start | optimization | evaluation | iterations | outcome | safe | M | clearance "
      "|\n|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|\n",
      runs);
  for (const std::string& name : names) {
    const BuiltinScene prim = *MakeBuiltinScene(name);
    struct Form {
      const char* label;
      BuiltinScene scene;
    };
    const std::vector<Form> forms = {{"primitives", prim},
                                     {"cloud 0.1", SurfaceCloudForm(prim, 0.05, 0.1)},
                                     {"cloud 0.05", SurfaceCloudForm(prim, 0.05, 0.05)}};
    for (const Form& f : forms) {
      const auto world = CollisionWorld::Create(f.scene.scene);
      for (bool nav : {false, true}) {
        const Row r = Measure(f.scene, nav, runs);
        const auto st = [&](const std::vector<double>& v) { return Summarize(v).median; };
        std::printf(
            "| %s | %s | %zu | %zu | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %s "
            "| %d/%d | %.3f | %.3f |\n",
            name.c_str(), f.label, f.scene.scene.obstacle_cloud.size(),
            world.ok() ? world->num_cloud_boxes() : 0, nav ? "AquaNav" : "AquaVis",
            Summarize(r.total).median, Summarize(r.total).p95, Summarize(r.total).max,
            st(r.objectives), st(r.warm), st(r.opt), st(r.eval), r.iterations, r.outcome.c_str(),
            r.safe, r.runs, r.m, r.clearance);
        std::fflush(stdout);
      }
    }
  }
}

// The seabed-pillars scene with its surfaces sampled at the spacing that gives ~`points` points.
BuiltinScene AtSize(double spacing, double voxel) {
  return SurfaceCloudForm(SeabedPillarsScene(), spacing, voxel);
}

void Sizes(int runs) {
  std::printf(
      "\n## Cloud size (seabed_pillars surfaces at decreasing spacing; AquaVis, %d runs)\n\n"
      "| spacing m | voxel m | points | voxels | boxes | index build ms (p50) | plan p50 ms | plan "
      "p95 ms | outcome |\n|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
      runs);
  for (double voxel : {0.1, 0.05}) {
    for (double spacing : {0.25, 0.1, 0.05, 0.035, 0.025}) {
      const BuiltinScene s = AtSize(spacing, voxel);
      std::vector<double> build;
      std::size_t voxels = 0, boxes = 0;
      for (int r = 0; r < std::max(5, runs); ++r) {
        const auto t0 = Clock::now();
        const auto w = CollisionWorld::Create(s.scene);
        build.push_back(Ms(t0));
        voxels = w->num_voxels();
        boxes = w->num_cloud_boxes();
      }
      const Row row = Measure(s, false, runs);
      std::printf("| %.3f | %.2f | %zu | %zu | %zu | %.2f | %.1f | %.1f | %s |\n", spacing, voxel,
                  s.scene.obstacle_cloud.size(), voxels, boxes, Summarize(build).median,
                  Summarize(row.total).median, Summarize(row.total).p95, row.outcome.c_str());
      std::fflush(stdout);
    }
  }
}

// The map-interpretation stage's cost (issue 26): the index build with the stage off and on,
// interleaved run by run so that machine noise hits both alike, on clean and degraded clouds.
void MapStage(int runs) {
  std::printf(
      "\n## The map-interpretation stage's cost (index build, off and on interleaved; %d runs)\n\n"
      "| cloud | points | voxels off | voxels on | boxes off | boxes on | build off ms (p50) | "
      "build on ms (p50) | stage ms (p50 of on - off) |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
      runs);
  std::vector<std::pair<std::string, BuiltinScene>> clouds = {
      {"seabed_pillars, 5 cm samples", AtSize(0.05, 0.1)},
      {"seabed_pillars, 2.5 cm samples", AtSize(0.025, 0.1)}};
  for (const MapDegradation& d : StandardDegradations()) {
    MapDegradation big = d;
    big.spacing = std::min(d.spacing, 0.025);
    if (d.name == "dense") continue;
    clouds.push_back({"seabed_pillars " + d.name + " at 2.5 cm",
                      DegradedCloudForm(SeabedPillarsScene(), big, 0.1, 1)});
  }
  for (const auto& [label, s] : clouds) {
    CollisionWorldOptions off, on;
    on.interpretation = ResolveMapInterpretation(s.scene.interpretation, RobotModel::Aqua2());
    std::vector<double> t_off, t_on, stage;
    std::size_t v_off = 0, v_on = 0, b_off = 0, b_on = 0;
    for (int r = 0; r < std::max(5, runs); ++r) {
      auto t0 = Clock::now();
      const auto a = CollisionWorld::Create(s.scene, off);
      t_off.push_back(Ms(t0));
      t0 = Clock::now();
      const auto b = CollisionWorld::Create(s.scene, on);
      t_on.push_back(Ms(t0));
      stage.push_back(t_on.back() - t_off.back());
      v_off = a->num_voxels();
      v_on = b->num_voxels();
      b_off = a->num_cloud_boxes();
      b_on = b->num_cloud_boxes();
    }
    std::printf("| %s | %zu | %zu | %zu | %zu | %zu | %.1f | %.1f | %.1f |\n", label.c_str(),
                s.scene.obstacle_cloud.size(), v_off, v_on, b_off, b_on, Summarize(t_off).median,
                Summarize(t_on).median, Summarize(stage).median);
    std::fflush(stdout);
  }
}

// Scans from `n` origins along the start-goal line (1.5 m above it), each point owned by the
// nearest origin: the cloud reordered so that every scan is one range.
Observations ScansAlong(const BuiltinScene& s, int n, PointCloud* cloud) {
  std::vector<Eigen::Vector3d> origins;
  origins.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    origins.push_back(s.start.position + (s.goal - s.start.position) * (i + 0.5) / n +
                      Eigen::Vector3d(0, 0, 1.5));
  }
  std::vector<PointCloud> parts;
  parts.resize(static_cast<std::size_t>(n));
  for (const Eigen::Vector3f& p : s.scene.obstacle_cloud) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < origins.size(); ++i) {
      if ((origins[i] - p.cast<double>()).norm() < (origins[best] - p.cast<double>()).norm()) {
        best = i;
      }
    }
    parts[best].push_back(p);
  }
  Observations obs;
  cloud->clear();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].empty()) continue;
    obs.scans.push_back({origins[i], cloud->size(), parts[i].size()});
    cloud->insert(cloud->end(), parts[i].begin(), parts[i].end());
  }
  return obs;
}

void UnknownSpace(int runs) {
  std::printf(
      "\n## Unknown space: the observation grid's cost (10 scans along the route; %d runs)\n\n"
      "| cloud | points | cell m | rays | observed cells | build ms (p50) | measure ms (p50, "
      "30 states) | unknown share of the straight line "
      "|\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
      runs);
  for (double spacing : {0.05, 0.025}) {
    const BuiltinScene s = AtSize(spacing, 0.1);
    PointCloud cloud;
    Observations obs = ScansAlong(s, 10, &cloud);
    Trajectory line;
    for (int i = 0; i < 30; ++i) {
      line.emplace_back(s.start.position + (s.goal - s.start.position) * i / 29.0,
                        s.start.orientation);
    }
    for (double cell : {0.1, 0.2, 0.3}) {
      obs.voxel_size = cell;
      if (!obs.Validate("", cloud).ok()) continue;
      std::vector<double> build, measure;
      UnknownSpaceReport r;
      std::uint64_t rays = 0, observed = 0;
      for (int k = 0; k < std::max(5, runs); ++k) {
        auto t0 = Clock::now();
        const ObservedSpace space(obs, cloud);
        build.push_back(Ms(t0));
        t0 = Clock::now();
        r = MeasureUnknownSpace(space, line, RobotModel::Aqua2().body_size);
        measure.push_back(Ms(t0));
        rays = space.rays();
        observed = space.observed_cells();
      }
      std::printf(
          "| seabed_pillars, %.1f cm samples | %zu | %.1f | %llu | %llu | %.1f | %.2f | "
          "%.3f |\n",
          spacing * 100, cloud.size(), cell, (unsigned long long)rays, (unsigned long long)observed,
          Summarize(build).median, Summarize(measure).median, r.overall);
      std::fflush(stdout);
    }
  }
}

// One plan's wall time, ms, and whether it answered the trajectory `same` (when given).
double TimedPlan(PlanRequest r, CandidateIndex index, PlanResult* out) {
  r.planner.candidates = index;
  const auto t0 = Clock::now();
  *out = Planner::Plan(r);
  return Ms(t0);
}

bool SameAnswer(const PlanResult& a, const PlanResult& b) {
  if (a.outcome != b.outcome || a.trajectory.size() != b.trajectory.size()) return false;
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    if (a.trajectory[i].position != b.trajectory[i].position) return false;
  }
  return true;
}

// The candidate broadphase, grid against FCL's tree, interleaved plan by plan (AquaVis, budget
// 20 s so that no plan is cut by its deadline and both must give the same answer).
void Broadphase(int runs) {
  std::printf(
      "\n## The candidate broadphase: grid against FCL's tree (11 scenes, AquaVis, median of %d "
      "interleaved plans each)\n\n| map | plans | same answers | grid p50 / p95 ms | tree p50 / "
      "p95 ms | grid / tree, geometric mean of the scenes' ratios (+- 1 SE) |\n"
      "|---|---:|---:|---|---|---|\n",
      runs);
  const std::vector<std::string> scenes = {"seabed_pillars",  "seabed_hull",    "ledge",
                                           "column_forest:1", "wall_gap",       "dense_clutter:1",
                                           "pillars",         "shipwreck",      "clutter:2",
                                           "column_forest:2", "dense_clutter:3"};
  for (const MapDegradation& d : StandardDegradations()) {
    if (d.name == "sparse" || d.name == "strays") continue;
    std::vector<double> grid_ms, tree_ms, log_ratio;
    int same = 0;
    for (const std::string& name : scenes) {
      const BuiltinScene s = DegradedCloudForm(*MakeBuiltinScene(name), d, 0.1, 1);
      PlanRequest r;
      r.start = s.start;
      r.goal = s.goal;
      r.scene = s.scene;
      r.planner.time_budget = 20;
      std::vector<double> g, t;
      PlanResult a, b;
      for (int k = 0; k < std::max(1, runs); ++k) {
        g.push_back(TimedPlan(r, CandidateIndex::kGrid, &a));
        t.push_back(TimedPlan(r, CandidateIndex::kFclTree, &b));
      }
      same += SameAnswer(a, b) ? 1 : 0;
      grid_ms.push_back(Summarize(g).median);
      tree_ms.push_back(Summarize(t).median);
      log_ratio.push_back(std::log(grid_ms.back() / tree_ms.back()));
    }
    double mean = 0, var = 0;
    for (double x : log_ratio) mean += x / double(log_ratio.size());
    for (double x : log_ratio) var += (x - mean) * (x - mean) / double(log_ratio.size() - 1);
    const double se = std::sqrt(var / double(log_ratio.size()));
    std::printf("| %s | %zu | %d | %.0f / %.0f | %.0f / %.0f | %.3f (%.3f - %.3f) |\n",
                d.name.c_str(), scenes.size(), same, Summarize(grid_ms).median,
                Summarize(grid_ms).p95, Summarize(tree_ms).median, Summarize(tree_ms).p95,
                std::exp(mean), std::exp(mean - se), std::exp(mean + se));
    std::fflush(stdout);
  }
}

void Representation(int runs) {
  std::printf(
      "\n## Merged boxes against one box per voxel (same runs, side by side)\n\n| scene | "
      "representation | objects | build ms | swept query us (p50) | plan p50 ms | outcome | M "
      "|\n|---|---|---:|---:|---:|---:|---|---:|\n");
  for (const char* name : {"seabed_pillars.cloud", "ledge.cloud", "dense_clutter:1.cloud"}) {
    const BuiltinScene s = *MakeBuiltinScene(name);
    for (CloudRepresentation rep :
         {CloudRepresentation::kMergedBoxes, CloudRepresentation::kVoxelBoxes}) {
      CollisionWorldOptions o;
      o.cloud = rep;
      const auto t0 = Clock::now();
      const auto w = CollisionWorld::Create(s.scene, o);
      const double build = Ms(t0);
      // The optimizer's query: 16 nearest within d_safe + margin of a segment's hull, near the
      // route.
      std::vector<double> q;
      DistanceQuery dq;
      dq.reach = 0.9;
      dq.all_within_reach = true;
      dq.max_contacts = 16;
      dq.exact_split = true;
      for (int k = 0; k < 200; ++k) {
        const double x = 0.5 + 15.0 * k / 200.0;
        const Pose a = Pose::FromXyzRpy(x, 0.3 * std::sin(x), -0.2, 0.3 * std::cos(x), 0, 0);
        const Pose b = Pose::FromXyzRpy(x + 0.5, 0.3 * std::sin(x + 0.5), -0.2, 0, 0, 0.1);
        const auto t1 = Clock::now();
        (void)w->SweptDistance(Eigen::Vector3d(0.65, 0.45, 0.13), a, b, dq);
        q.push_back(Ms(t1) * 1e3);
      }
      // The planner always uses the default (merged); the voxel-box plan is timed through a
      // scene whose cloud cannot merge: not available, so only the queries are compared here.
      std::printf("| %s | %s | %zu | %.1f | %.1f |", name, ToString(rep), w->num_cloud_boxes(),
                  build, Summarize(q).median);
      if (rep == CloudRepresentation::kMergedBoxes) {
        const Row r = Measure(s, false, runs);
        std::printf(" %.1f | %s | %.3f |\n", Summarize(r.total).median, r.outcome.c_str(), r.m);
      } else {
        std::printf(" - | - | - |\n");
      }
      std::fflush(stdout);
    }
  }
}

// Cases the tests do not contain (section "odd", not in the default set): thinner obstacles,
// denser clouds, odd but valid requests. Each plan's motion is sampled at 33 points a segment
// against the exact primitives ("dense-exact", metres; d_safe = 0.6).
void OddOne(const char* label, const BuiltinScene& prim, const BuiltinScene& form) {
  const auto exact = CollisionWorld::Create(prim.scene);
  for (bool nav : {false, true}) {
    PlanRequest r;
    r.start = form.start;
    r.goal = form.goal;
    r.scene = form.scene;
    r.aquanav_mode = nav;
    r.planner.time_budget = 5;
    const PlanResult res = Planner::Plan(r);
    double worst = std::numeric_limits<double>::infinity(), roll = 0;
    for (std::size_t i = 0; IsSafe(res.outcome) && i + 1 < res.trajectory.size(); ++i) {
      for (int j = 0; j <= 32; ++j) {
        const Pose p = InterpolateMotion(res.trajectory[i], res.trajectory[i + 1], j / 32.0);
        worst = std::min(worst, exact->BodyDistance(r.robot.body_size, p).min_distance());
      }
    }
    for (const Waypoint& w : res.waypoints) roll = std::max(roll, std::abs(w.roll));
    std::printf("| %s | %zu | %s | %s | %.2f | %.1f | %.3f | %.0f |\n", label,
                form.scene.obstacle_cloud.size(), nav ? "AquaNav" : "AquaVis",
                ToString(res.outcome), res.metrics.m, res.timings.total * 1e3, worst,
                roll * 180 / M_PI);
    std::fflush(stdout);
  }
}

void Odd() {
  std::printf(
      "\n## Cases outside the tests (one plan each, 5 s budget)\n\n| case | points | mode | "
      "outcome "
      "| M | plan ms | dense-exact clearance m | max roll deg "
      "|\n|---|---:|---|---|---:|---:|---:|---:|\n");
  BuiltinScene thin = ColumnForestScene(3);
  for (Obstacle& o : thin.scene.obstacles) {
    if (o.type == ShapeType::kCylinder && o.radius < 0.1) o.radius = 0.02;
  }
  OddOne("columns r = 2 cm, primitives", thin, thin);
  OddOne("columns r = 2 cm, 1 cm samples, voxel 0.05", thin, SurfaceCloudForm(thin, 0.01, 0.05));
  BuiltinScene plate = WallGapScene();
  for (Obstacle& o : plate.scene.obstacles) {
    if (o.size.x() < 0.5) o.size.x() = 0.02;
  }
  OddOne("2 cm plate wall with a gap, primitives", plate, plate);
  OddOne("2 cm plate wall, 2 cm samples, voxel 0.05", plate, SurfaceCloudForm(plate, 0.02, 0.05));
  const BuiltinScene sp = SeabedPillarsScene();
  OddOne("seabed_pillars, 1.8 cm samples", sp, SurfaceCloudForm(sp, 0.018, 0.1));
  BuiltinScene ledge = LedgeScene();
  ledge.start = Pose::FromXyzRpy(0, 0, 0, M_PI, 0, M_PI);  // upside down, facing away
  OddOne("ledge cloud, start upside down and backwards", ledge, SurfaceCloudForm(ledge, 0.05, 0.1));
  BuiltinScene up = SeabedHullScene();
  up.start = Pose::FromXyzRpy(8, 0, -0.2, 0, 0, 0);
  up.goal = Eigen::Vector3d(8, 0.5, 4.5);
  OddOne("seabed_hull cloud, vertical ascent", up, SurfaceCloudForm(up, 0.05, 0.1));
  BuiltinScene off = DenseClutterScene(21);
  off.goal = Eigen::Vector3d(16, 2, 1);
  OddOne("dense_clutter:21 cloud (3 cm, 0.05), off-axis goal", off,
         SurfaceCloudForm(off, 0.03, 0.05));
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 30;
  std::vector<std::string> sections = {"scenes", "sizes", "representation"};
  std::vector<std::string> scenes = HardSceneNames();
  aquavis::program::FlagTable t("cloud_bench",
                                "Clouds at real scale: the hard scenes as primitives and as dense "
                                "surface clouds (docs/benchmarks.md).");
  t.Int("--runs", &runs, 1, 100000, "N", "repetitions per measured case");
  t.List("--sections", &sections,
         {"scenes", "sizes", "representation", "odd", "map", "unknown", "broadphase"}, "LIST",
         "what to measure");
  t.List("--scenes", &scenes, {}, "LIST", "the hard scenes of the scenes section");
  t.ExitCode(0, "the tables were printed");
  t.ParseOrExit(argc, argv);
  for (const std::string& s : scenes) {
    if (!MakeBuiltinScene(s)) t.Fail("--scenes: unknown scene '" + s + "'");
  }
  auto has = [&](const char* s) {
    return std::find(sections.begin(), sections.end(), s) != sections.end();
  };
  if (has("scenes")) Scenes(runs, scenes);
  if (has("sizes")) Sizes(runs);
  if (has("representation")) Representation(runs);
  if (has("odd")) Odd();
  if (has("map")) MapStage(runs);
  if (has("unknown")) UnknownSpace(runs);
  if (has("broadphase")) Broadphase(runs);
  return 0;
}

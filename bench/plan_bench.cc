// Planning benchmark (docs/benchmarks.md): planning-time distribution of the AquaVis planner on
// Pillars, Shipwreck and clutter (n = 30, 15 objectives, one core), with the per-stage breakdown;
// side by side in the same run, OMPL's RRT-Connect plus path simplification on the same scenes;
// then how planning time grows with the number of states and with obstacle voxels.
//
//   plan_bench [--runs 50] [--sections distribution,ompl,states,voxels,forms]
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "aquavis/planner/planner.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "bench_util.h"

namespace {

using namespace aquavis;
using Clock = std::chrono::steady_clock;
namespace ob = ompl::base;
namespace og = ompl::geometric;

using bench::Request;
using bench::Stats;
using bench::Summarize;

struct OmplResult {
  bool solved = false;
  double seconds = 0;
  TrajectoryMetrics metrics;
};

// RRT-Connect in position space, states valid when the body facing the goal clears every obstacle
// by the robot's clearance, 1 s budget, then OMPL's path simplification; scored by our evaluator
// after resampling to n states facing along the path.
OmplResult Ompl(const PlanRequest& req, const CollisionWorld& world, unsigned seed) {
  OmplResult out;
  const auto t0 = Clock::now();
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds b(3);
  const Eigen::Vector3d lo = req.start.position.cwiseMin(req.goal) - Eigen::Vector3d::Constant(5);
  const Eigen::Vector3d hi = req.start.position.cwiseMax(req.goal) + Eigen::Vector3d::Constant(5);
  for (int k = 0; k < 3; ++k) {
    b.setLow(k, lo[k]);
    b.setHigh(k, hi[k]);
  }
  space->setBounds(b);
  og::SimpleSetup ss(space);
  const Eigen::Quaterniond facing = FacingAlong(req.goal - req.start.position);
  DistanceQuery q;
  q.reach = req.robot.clearance;
  ss.setStateValidityChecker([&](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    const DistanceResult r = world.BodyDistance(
        req.robot.body_size, Pose({v->values[0], v->values[1], v->values[2]}, facing), q);
    return r.empty() || r.min_distance() >= req.robot.clearance;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.002);
  ob::ScopedState<> start(space), goal(space);
  for (int k = 0; k < 3; ++k) {
    start[k] = req.start.position[k];
    goal[k] = req.goal[k];
  }
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ompl::RNG::setSeed(seed);
  const ob::PlannerStatus st = ss.solve(1.0);
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }
  ss.simplifySolution();
  og::PathGeometric path = ss.getSolutionPath();
  path.interpolate(req.optimizer.states);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  Trajectory t;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    t.push_back(Pose({v->values[0], v->values[1], v->values[2]}, facing));
  }
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if ((t[i + 1].position - t[i].position).norm() > 1e-9) {
      t[i].orientation = FacingAlong(t[i + 1].position - t[i].position);
    }
  }
  if (t.size() > 1) t.back().orientation = t[t.size() - 2].orientation;
  ObjectiveMemory m;
  (void)ExtractObjectives(req.scene.feature_cloud, {}, &m);
  auto objectives = CombineObjectivePoints(m, req.user_objectives);
  TrajectoryEvaluator e(req.robot, world);
  auto metrics = e.Evaluate(t, *objectives);
  out.solved = metrics.ok();
  if (metrics.ok()) out.metrics = *metrics;
  return out;
}

struct DistributionRow {
  std::string scene, mode;
  std::vector<double> t, obj, ws, opt, ev, it, m, len, clr;
  int safe = 0;
};
using OmplRows = std::vector<std::pair<std::string, OmplResult>>;

double MedianOf(const std::vector<double>& v) { return v.empty() ? NAN : Summarize(v).median; }

// `runs` plans of one scene in one mode (clutter: seeds 1..runs), and OMPL beside the AquaVis
// ones (every clutter seed, the first 10 runs of the others).
DistributionRow RunScene(const std::string& name, bool nav, int runs, bool with_ompl,
                         OmplRows* ompl_rows) {
  DistributionRow row;
  row.scene = name;
  row.mode = nav ? "AquaNav" : "AquaVis";
  for (int r = 0; r < runs; ++r) {
    const BuiltinScene s = name == "clutter" ? ClutterScene(r + 1) : *MakeBuiltinScene(name);
    PlanRequest req = Request(s);
    req.aquanav_mode = nav;
    const PlanResult p = Planner::Plan(req);
    row.t.push_back(p.timings.total * 1e3);
    row.obj.push_back(p.timings.objectives * 1e3);
    row.ws.push_back(p.timings.warm_start * 1e3);
    row.opt.push_back(p.timings.optimization * 1e3);
    row.ev.push_back(p.timings.evaluation * 1e3);
    row.it.push_back(p.iterations);
    if (IsSafe(p.outcome)) {
      ++row.safe;
      row.m.push_back(p.metrics.m);
      row.len.push_back(p.metrics.path_length);
      row.clr.push_back(p.metrics.min_segment_clearance);
    }
    if (!nav && with_ompl && (name == "clutter" || r < 10)) {
      auto world = CollisionWorld::Create(req.scene);
      ompl_rows->emplace_back(name, Ompl(req, *world, 1000 + r));
    }
  }
  return row;
}

void PrintOmplSideBySide(const std::vector<DistributionRow>& rows, const OmplRows& ompl_rows) {
  std::printf(
      "\n## Side by side: OMPL RRT-Connect + simplification versus the optimizer (medians)\n\n");
  std::printf(
      "| scene | planner | solved | time ms | length m | M | min clearance m "
      "|\n|---|---|---:|---:|---:|---:|---:|\n");
  for (const char* scene_name : {"pillars", "shipwreck", "clutter"}) {
    const std::string name = scene_name;
    std::vector<double> t, len, m, clr;
    int solved = 0, total = 0;
    for (const auto& [n, o] : ompl_rows) {
      if (n != name) continue;
      ++total;
      t.push_back(o.seconds * 1e3);
      if (o.solved) {
        ++solved;
        len.push_back(o.metrics.path_length);
        m.push_back(o.metrics.m);
        clr.push_back(o.metrics.min_segment_clearance);
      }
    }
    std::printf("| %s | OMPL RRT-Connect | %d/%d | %.1f | %.2f | %.3f | %.3f |\n", name.c_str(),
                solved, total, MedianOf(t), MedianOf(len), MedianOf(m), MedianOf(clr));
    for (const DistributionRow& row : rows) {
      if (row.scene != name) continue;
      std::printf("| %s | %s | %d/%zu | %.1f | %.2f | %.3f | %.3f |\n", name.c_str(),
                  row.mode.c_str(), row.safe, row.t.size(), MedianOf(row.t), MedianOf(row.len),
                  MedianOf(row.m), MedianOf(row.clr));
    }
  }
}

void Distribution(int runs, bool with_ompl) {
  std::printf("\n## Planning time, n = 30, 15 objectives (%d runs each)\n\n", runs);
  std::printf(
      "| scene | mode | safe | median ms | p95 ms | max ms | objectives ms | warm start ms | "
      "optimization ms | evaluation ms | iterations (median) | M (median) |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<DistributionRow> rows;
  OmplRows ompl_rows;
  for (const char* scene_name : {"pillars", "shipwreck", "clutter"}) {
    for (bool nav : {false, true}) {
      const DistributionRow row = RunScene(scene_name, nav, runs, with_ompl, &ompl_rows);
      const Stats st = Summarize(row.t);
      std::printf(
          "| %s | %s | %d/%d | %.1f | %.1f | %.1f | %.2f | %.1f | %.1f | %.1f | %.0f | %.3f |\n",
          row.scene.c_str(), row.mode.c_str(), row.safe, runs, st.median, st.p95, st.max,
          MedianOf(row.obj), MedianOf(row.ws), MedianOf(row.opt), MedianOf(row.ev),
          MedianOf(row.it), MedianOf(row.m));
      std::fflush(stdout);
      rows.push_back(row);
    }
  }
  if (with_ompl) PrintOmplSideBySide(rows, ompl_rows);
}

void States() {
  std::printf(
      "\n## Planning time versus states (Pillars, AquaVis, median of 5)\n\n| states | median ms | "
      "iterations | outcome |\n|---:|---:|---:|---|\n");
  for (int n : {10, 20, 30, 50, 100}) {
    std::vector<double> t;
    PlanResult last;
    for (int r = 0; r < 5; ++r) {
      last = Planner::Plan(Request(PillarsScene(), n));
      t.push_back(last.timings.total * 1e3);
    }
    std::printf("| %d | %.1f | %d | %s |\n", n, Summarize(t).median, last.iterations,
                ToString(last.outcome));
    std::fflush(stdout);
  }
}

void Voxels() {
  std::printf(
      "\n## Planning time versus obstacle voxels (Pillars plus a voxel floor 0.8 m below the "
      "path, AquaVis, median of 5)\n\n| voxels | median ms | iterations | outcome "
      "|\n|---:|---:|---:|---|\n");
  for (int voxels : {100, 1000, 10000, 100000}) {
    BuiltinScene s = PillarsScene();
    s.scene.obstacle_cloud.clear();
    s.scene.voxel_size = 0.1;
    const int side = int(std::lround(std::sqrt(double(voxels))));
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        const double half = 0.5 * side;
        s.scene.obstacle_cloud.emplace_back(float(6.0 + (i - half + 0.5) * 0.1),
                                            float((j - half + 0.5) * 0.1), -0.85f);
      }
    }
    std::vector<double> t;
    PlanResult last;
    for (int r = 0; r < 5; ++r) {
      last = Planner::Plan(Request(s));
      t.push_back(last.timings.total * 1e3);
    }
    std::printf("| %d | %.1f | %d | %s |\n", side * side, Summarize(t).median, last.iterations,
                ToString(last.outcome));
    std::fflush(stdout);
  }
}

// Which formulation converges better: collision as constraints or as an l1 penalty, with
// limited-memory or Gauss-Newton Hessians, on the same scenes.
void Forms() {
  std::printf(
      "\n## Formulations (Pillars, Shipwreck, Narrow passage, clutter seeds 1-10; AquaVis)\n\n"
      "| collision | Hessian | converged first try | safe | median iterations | median ms |\n"
      "|---|---|---:|---:|---:|---:|\n");
  for (CollisionForm form : {CollisionForm::kConstraint, CollisionForm::kPenalty}) {
    for (HessianMode h :
         {HessianMode::kHybrid, HessianMode::kLimitedMemory, HessianMode::kGaussNewton}) {
      std::vector<double> it, t;
      int first = 0, safe = 0, total = 0;
      std::vector<BuiltinScene> scenes = {PillarsScene(), ShipwreckScene(), NarrowPassageScene()};
      for (int k = 1; k <= 10; ++k) scenes.push_back(ClutterScene(k));
      for (const BuiltinScene& s : scenes) {
        PlanRequest req = Request(s);
        req.optimizer.collision = form;
        req.optimizer.hessian = h;
        const PlanResult p = Planner::Plan(req);
        ++total;
        first += p.outcome == PlanOutcome::kConverged;
        safe += IsSafe(p.outcome);
        it.push_back(p.iterations);
        t.push_back(p.timings.total * 1e3);
      }
      std::printf("| %s | %s | %d/%d | %d/%d | %.0f | %.0f |\n", ToString(form), ToString(h), first,
                  total, safe, total, Summarize(it).median, Summarize(t).median);
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 50;
  std::vector<std::string> sections = {"distribution", "ompl", "states", "voxels", "forms"};
  aquavis::program::FlagTable t("plan_bench",
                                "Planning on the built-in scenes: distributions over random "
                                "problems, OMPL side by side, states, voxels, scene forms "
                                "(docs/benchmarks.md).");
  t.Int("--runs", &runs, 1, 100000, "N", "problems per distribution");
  t.List("--sections", &sections, {"distribution", "ompl", "states", "voxels", "forms"}, "LIST",
         "what to measure (ompl: beside distribution)");
  t.ExitCode(0, "the tables were printed");
  t.ParseOrExit(argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto has = [&](const char* s) {
    return std::find(sections.begin(), sections.end(), s) != sections.end();
  };
  if (has("distribution")) Distribution(runs, has("ompl"));
  if (has("states")) States();
  if (has("voxels")) Voxels();
  if (has("forms")) Forms();
  return 0;
}

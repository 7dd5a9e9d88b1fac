// aquavis-demo: the main job on a built-in scene, in-process (the gRPC service comes next).
// Extracts the visual objectives of the scene's feature cloud (DBSCAN + bounded memory), evaluates
// two hand-made trajectories (the straight line, and a rolled detour), then plans the scene with
// the optimizer in AquaVis and AquaNav mode and prints them side by side.
// Flags: `aquavis-demo --help` (the table in main()).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/planner.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/planner/trajectory_evaluator.h"
#include "aquavis/planner/warm_starts.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/scenes/builtin_scenes.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

double SmoothStep(double t) {
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return t * t * (3 - 2 * t);
}

// Detour: up to 0.75 m towards the pillars and 0.5 m up, rolled +90 deg (camera towards +y).
aquavis::Trajectory Detour(const aquavis::BuiltinScene& s, int n) {
  aquavis::Trajectory t;
  const double len = (s.goal - s.start.position).norm();
  std::vector<Eigen::Vector3d> p(n);
  std::vector<double> roll(n);
  for (int i = 0; i < n; ++i) {
    const double x = len * i / double(n - 1);
    const double w = SmoothStep(x / 2.0) * (1.0 - SmoothStep((x - 9.5) / 2.0));
    p[i] = s.start.position + Eigen::Vector3d(x, 0.75 * w, 0.5 * w);
    roll[i] = 0.5 * kPi * w;
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = (i + 1 < n) ? (p[i + 1] - p[i]) : (p[i] - p[i - 1]);
    t.push_back(aquavis::Pose(p[i], aquavis::FacingAlong(d, roll[i])));
  }
  return t;
}

int Fail(const std::string& m) {
  std::fprintf(stderr, "aquavis-demo: %s\n", m.c_str());
  return 1;
}

double Ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

// The two hand-made trajectories scored by the evaluator; false (printed) on an error.
bool ScoreHandMade(const aquavis::BuiltinScene& scene, const aquavis::RobotModel& robot,
                   const aquavis::CollisionWorld& world,
                   const std::vector<Eigen::Vector3d>& objectives, int states) {
  aquavis::TrajectoryEvaluator evaluator(robot, world);
  struct Row {
    const char* name;
    aquavis::Trajectory traj;
  };
  const Row rows[] = {{"straight", aquavis::StraightLine(scene.start, scene.goal, states)},
                      {"detour", Detour(scene, states)}};
  std::printf("%-10s %6s %10s %14s %14s %6s %10s %12s\n", "trajectory", "M", "length_m",
              "min_state_m", "min_swept_m", "safe", "d_obj_m", "d_align_m");
  for (const Row& r : rows) {
    auto m = evaluator.Evaluate(r.traj, objectives);
    if (!m.ok()) {
      Fail(m.status().ToString());
      return false;
    }
    std::printf("%-10s %6.3f %10.3f %14.3f %14.3f %6s %10.3f %12.4f\n", r.name, m->m,
                m->path_length, m->min_state_clearance, m->min_segment_clearance,
                m->collision_free ? "yes" : "NO", m->mean_d_obj, m->mean_d_align);
  }
  return true;
}

// The scene planned in AquaVis and AquaNav mode, one table row each.
void PlanBothModes(const aquavis::BuiltinScene& scene, const aquavis::RobotModel& robot,
                   int states) {
  std::printf("\nplanned (Ipopt, %d states, clearance %.2f m over every swept segment):\n", states,
              robot.clearance);
  std::printf("%-8s %-22s %6s %10s %14s %10s %10s %9s  %s\n", "mode", "outcome", "M", "length_m",
              "min_swept_m", "max_roll", "time_ms", "iters", "initialization");
  for (bool nav : {false, true}) {
    aquavis::PlanRequest req;
    req.start = scene.start;
    req.goal = scene.goal;
    req.robot = robot;
    req.scene = scene.scene;
    req.optimizer.states = states;
    req.aquanav_mode = nav;
    const aquavis::PlanResult p = aquavis::Planner::Plan(req);
    double roll = 0;
    for (const auto& w : p.waypoints) roll = std::max(roll, std::abs(w.roll));
    std::printf("%-8s %-22s %6.3f %10.3f %14.3f %9.0f° %10.1f %9d  %s\n",
                nav ? "AquaNav" : "AquaVis", aquavis::ToString(p.outcome), p.metrics.m,
                p.metrics.path_length, p.metrics.min_segment_clearance, roll * 180 / kPi,
                p.timings.total * 1e3, p.iterations,
                aquavis::IsSafe(p.outcome) ? p.initialization.c_str() : p.reason.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_name = "pillars", robot_name = "aqua2";
  int states = 30;
  aquavis::program::FlagTable t(
      "aquavis-demo",
      "The main job in-process on a built-in scene: extract its visual objectives, score two "
      "hand-made trajectories, then plan it in AquaVis and AquaNav mode, side by side.");
  t.String("--scene", &scene_name, "NAME", "a built-in scene (aquavis-scene --help lists them)");
  t.String("--robot", &robot_name, "PRESET", "aqua2 or aqua2_dual");
  t.Int("--states", &states, 2, 10000, "N", "states of every trajectory");
  t.ExitCode(0, "the tables were printed");
  t.ExitCode(1, "the planner reported an error (printed on stderr)");
  t.ParseOrExit(argc, argv);
  const auto scene = aquavis::MakeBuiltinScene(scene_name);
  if (!scene) t.Fail("--scene: unknown scene '" + scene_name + "'");
  const auto robot = aquavis::RobotPreset(robot_name);
  if (!robot) t.Fail("--robot: unknown preset '" + robot_name + "'");

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto world = aquavis::CollisionWorld::Create(scene->scene);
  if (!world.ok()) return Fail(world.status().ToString());
  const auto t1 = Clock::now();
  aquavis::ObjectiveMemory memory;
  aquavis::ExtractionOptions ext;
  auto extracted = aquavis::ExtractObjectives(scene->scene.feature_cloud, ext, &memory);
  if (!extracted.ok()) return Fail(extracted.status().ToString());
  const auto t2 = Clock::now();
  const auto objectives = memory.Positions();

  std::printf("scene %s: %s\n", scene->name.c_str(), scene->description.c_str());
  std::printf("  %zu primitives, %zu voxels (%.2f m) built in %.1f ms\n",
              scene->scene.obstacles.size(), world->num_voxels(), scene->scene.voxel_size,
              Ms(t1 - t0));
  std::printf("  DBSCAN eps %.2f m, min_points %d on %zu features: %zu objectives in %.2f ms\n",
              ext.dbscan.eps, ext.dbscan.min_points, scene->scene.feature_cloud.size(),
              objectives.size(), Ms(t2 - t1));
  for (std::size_t k = 0; k < objectives.size(); ++k) {
    std::printf("    objective %zu: (%.2f, %.2f, %.2f), %d points\n", k, objectives[k].x(),
                objectives[k].y(), objectives[k].z(), extracted->cluster_sizes[k]);
  }
  std::printf("robot %s: %zu camera(s), clearance %.2f m, d_vis %.2f m\n\n", robot->name.c_str(),
              robot->cameras.size(), robot->clearance, robot->d_vis);
  if (!ScoreHandMade(*scene, *robot, *world, objectives, states)) return 1;
  PlanBothModes(*scene, *robot, states);
  return 0;
}

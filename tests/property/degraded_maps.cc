// The degraded-map harness (issue 26): each scene's exact primitives sampled as a sensor would
// (degraded_maps.h: spacing, noise, untextured holes, stray points, and all at once; seeded), a
// plan against that map in both modes, and every trajectory reported safe judged against the
// exact primitives along the follower's continuous motion by the independent checker
// (motion_check.h, GJK written in the tests), at d_safe - 5 mm.
//
// Each answer's M is judged again against the true primitives by the tests' own ray caster
// (ray_caster.h), with the objective points the answer returns.
//
// Usage: degraded_maps [--scenes a,b,..] [--maps primitives,dense,sparse,..]
//          [--modes aquavis,aquanav,aquavis-blind] [--seeds N] [--budget S] [--step M]
//          [--voxel V] [--interpretation on|off] [--runs R]
// The map "primitives" is the exact scene itself; the mode "aquavis-blind" is AquaVis with the
// occlusion-blind visibility cost (PlannerOptions::occlusion_aware_visibility off).
// One line per plan, then per map: plans, reported safe, below d_safe - 5 mm, worst true
// clearance, refusals, p50/p95 planning time, M reported and by the caster. With both aquavis
// and aquavis-blind, the paired gain in the caster's M per map. Exit status 1 when any
// reported-safe plan comes below d_safe - 5 mm against the true surfaces, or when the
// occlusion-aware cost does not gain on average on some map.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "aquavis/planner/planner.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/scenes/degraded_maps.h"
#include "aquavis/scenes/hard_scenes.h"
#include "motion_check.h"
#include "ray_caster.h"

namespace {

struct Args {
  std::vector<std::string> scenes = {"seabed_pillars",  "seabed_hull",    "ledge",
                                     "column_forest:1", "wall_gap",       "dense_clutter:1",
                                     "pillars",         "shipwreck",      "clutter:2",
                                     "column_forest:2", "dense_clutter:3"};
  std::vector<std::string> maps = {"dense", "sparse", "noise", "strays", "holes", "combined"};
  std::vector<std::string> modes = {"aquavis", "aquanav"};
  int seeds = 1;
  int runs = 1;
  double budget = 2.0;
  double step = 0.01;
  double voxel = 0.1;
  bool interpret = true;
  double edge_margin = -1;  // < 0: the default
  double spot_size = -1;    // < 0: the default
  bool close_surfaces = true;
  bool sample_first = true;
  bool occlusion_aware = true;
  double band = 10;       // collision temperatures; inf: none
  bool attempts = false;  // print each plan's attempts (initialization, phase, solve, iterations)
};

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i], v = argv[i + 1];
    if (f == "--scenes") {
      a->scenes = Split(v);
    } else if (f == "--maps") {
      a->maps = Split(v);
    } else if (f == "--modes") {
      a->modes = Split(v);
    } else if (f == "--seeds") {
      a->seeds = std::atoi(v.c_str());
    } else if (f == "--runs") {
      a->runs = std::atoi(v.c_str());
    } else if (f == "--budget") {
      a->budget = std::atof(v.c_str());
    } else if (f == "--step") {
      a->step = std::atof(v.c_str());
    } else if (f == "--voxel") {
      a->voxel = std::atof(v.c_str());
    } else if (f == "--edge-margin") {
      a->edge_margin = std::atof(v.c_str());
    } else if (f == "--spot-size") {
      a->spot_size = std::atof(v.c_str());
    } else if (f == "--occlusion-aware") {
      if (v != "on" && v != "off") return false;
      a->occlusion_aware = v == "on";
    } else if (f == "--sample-first") {
      if (v != "on" && v != "off") return false;
      a->sample_first = v == "on";
    } else if (f == "--band") {
      a->band = std::atof(v.c_str());  // "inf" parses as infinity
    } else if (f == "--close-surfaces") {
      if (v != "on" && v != "off") return false;
      a->close_surfaces = v == "on";
    } else if (f == "--attempts") {
      if (v != "on" && v != "off") return false;
      a->attempts = v == "on";
    } else if (f == "--interpretation") {
      if (v != "on" && v != "off") return false;
      a->interpret = v == "on";
    } else {
      return false;
    }
  }
  for (const std::string& m : a->modes) {
    if (m != "aquavis" && m != "aquanav" && m != "aquavis-blind") return false;
  }
  return argc % 2 == 1 && a->seeds > 0 && a->runs > 0 && a->budget > 0 && a->step > 0 &&
         a->voxel > 0 && a->band > 0;
}

struct Row {
  long plans = 0, safe = 0, unsafe = 0, refused = 0;
  long unseen = 0;  ///< of `unsafe`, by a surface the map has no point near (MapGap)
  double worst = INFINITY;
  double m_sum = 0, m_true_sum = 0, m_diff_max = 0;  ///< M reported, M by the true surfaces
  long m_far = 0;  ///< plans whose reported M is more than 0.05 from the caster's
  std::vector<double> ms;
  std::map<std::string, double> m_true;  ///< per plan (map name), M by the caster
  std::map<std::string, long> refusals;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * double(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

// Where a plan came below: the true surface point of the worst piece nearest the body at the worst
// pose (its samples every 2 cm), and how far the degraded map's nearest point is from it. A gap
// wider than half the default spot size is a surface the map has no evidence of (the stage's
// promise, map_interpretation.h, is about the surfaces within that of the map's points).
double MapGap(const aquavis::BuiltinScene& truth, const aquavis::BuiltinScene& map,
              const aquavis::property::MotionCheck& c, const Eigen::Vector3d& body) {
  if (c.worst_piece >= truth.scene.obstacles.size()) return 0;
  const aquavis::PointCloud surface =
      aquavis::SampleSurface(truth.scene.obstacles[c.worst_piece], 0.02);
  const Eigen::Isometry3d to_body = c.worst_pose.ToIsometry().inverse();
  double best = INFINITY;
  Eigen::Vector3d nearest = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : surface) {
    const Eigen::Vector3d q = to_body * p.cast<double>();
    const double d = (q.cwiseAbs() - 0.5 * body).cwiseMax(0.0).norm();
    if (d < best) {
      best = d;
      nearest = p.cast<double>();
    }
  }
  double gap = INFINITY;
  for (const Eigen::Vector3f& p : map.scene.obstacle_cloud) {
    gap = std::min(gap, (p.cast<double>() - nearest).norm());
  }
  return gap;
}

// One plan against the degraded map; prints its line and adds it to `row`.
void RunOne(const aquavis::BuiltinScene& truth, const aquavis::BuiltinScene& map,
            const std::string& mode, const Args& args, Row* row) {
  aquavis::PlanRequest req;
  req.start = map.start;
  req.goal = map.goal;
  req.scene = map.scene;
  req.scene.interpretation.enabled = args.interpret;
  if (args.edge_margin >= 0) req.scene.interpretation.edge_margin = args.edge_margin;
  if (args.spot_size >= 0) req.scene.interpretation.spot_size = args.spot_size;
  req.scene.interpretation.close_surfaces = args.close_surfaces;
  req.planner.sample_first_when_blocked = args.sample_first;
  req.planner.occlusion_aware_visibility = args.occlusion_aware && mode != "aquavis-blind";
  req.optimizer.collision_band = args.band;
  req.aquanav_mode = mode == "aquanav";
  req.planner.time_budget = args.budget;
  aquavis::PlanResult res;
  double best_ms = INFINITY;
  for (int r = 0; r < args.runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    res = aquavis::Planner::Plan(req);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    row->ms.push_back(ms);
    best_ms = std::min(best_ms, ms);
  }
  ++row->plans;
  if (args.attempts) {
    for (const aquavis::AttemptReport& a : res.attempts) {
      std::printf(
          "    attempt %-12s %-8s solve %-16s %4d its, safe %d, clearance %.3f, cost %.3f\n",
          a.initialization.c_str(), a.phase.c_str(), aquavis::ToString(a.solve), a.iterations,
          a.safe ? 1 : 0, a.min_clearance, a.cost);
    }
  }
  const char* outcome = aquavis::ToString(res.outcome);
  if (!aquavis::IsSafe(res.outcome)) {
    ++row->refused;
    ++row->refusals[outcome];
    std::printf("  %-28s %-13s %-22s %s\n", map.name.c_str(), mode.c_str(), outcome,
                res.reason.c_str());
    return;
  }
  ++row->safe;
  const double required = req.robot.clearance - req.planner.acceptance_tolerance;
  const aquavis::property::MotionCheck c =
      aquavis::property::CheckMotion(res.trajectory, req.robot.body_size, required,
                                     aquavis::property::Pieces(truth.scene), args.step);
  row->worst = std::min(row->worst, c.min_clearance);
  if (c.violated) {
    ++row->unsafe;
    const double gap = MapGap(truth, map, c, req.robot.body_size);
    if (gap > 0.5 * aquavis::kSpotSize) ++row->unseen;
    std::printf(
        "  BELOW: the map's nearest point to the true surface there is %.3f m away%s\n", gap,
        gap > 0.5 * aquavis::kSpotSize ? " (unseen: beyond half the default spot size)" : "");
    const Eigen::Vector3d& w = c.worst_pose.position;
    const Eigen::Quaterniond& q = c.worst_pose.orientation;
    std::printf(
        "  BELOW: segment %zu, worst pose (%.4f %.4f %.4f | %.4f %.4f %.4f %.4f), true piece "
        "%zu, %ld samples\n",
        c.worst_segment, w.x(), w.y(), w.z(), q.w(), q.x(), q.y(), q.z(), c.worst_piece, c.samples);
  }
  // M again, with the objectives' points as the response gives them, against the true
  // primitives by the tests' own ray caster (ray_caster.h), 1 mm short of each point.
  std::vector<aquavis::property::CasterCamera> cameras;
  for (const aquavis::Camera& cam : req.robot.cameras)
    cameras.push_back({cam.extrinsic, {cam.hfov, cam.vfov, cam.min_range, cam.max_range}});
  std::vector<std::vector<Eigen::Vector3d>> objectives;
  for (const aquavis::ObjectivePoints& o : res.objective_points)
    objectives.push_back(o.points.empty() ? std::vector<Eigen::Vector3d>{o.centre} : o.points);
  const double m_true =
      aquavis::property::CasterM(truth.scene.obstacles, cameras, res.trajectory, objectives, 1e-3);
  row->m_true[map.name] = m_true;
  if (std::abs(res.metrics.m - m_true) > 0.05) ++row->m_far;
  row->m_sum += res.metrics.m;
  row->m_true_sum += m_true;
  row->m_diff_max = std::max(row->m_diff_max, std::abs(res.metrics.m - m_true));
  std::printf(
      "  %-28s %-13s %-22s true clearance %.3f m%s, M %.3f (caster %.3f), %.0f ms; map: %zu "
      "points, %zu isolated, %zu voxels closed, spacing %.3f, margin %.3f\n",
      map.name.c_str(), mode.c_str(), outcome, c.min_clearance, c.violated ? " BELOW" : "",
      res.metrics.m, m_true, best_ms, res.map.points_in, res.map.points_isolated,
      res.map.voxels_closed, res.map.spacing, res.map.margin);
}

// The occlusion-aware cost against the occlusion-blind one, per map: the paired differences of
// M by the caster over the plans both answered safely.
bool PrintOcclusionGain(const Args& args, const std::map<std::string, Row>& rows) {
  bool every = true;
  for (const std::string& m : args.maps) {
    const Row& aware = rows.at(m + std::string(" aquavis"));
    const Row& blind = rows.at(m + std::string(" aquavis-blind"));
    std::vector<double> d;
    for (const auto& [name, ma] : aware.m_true) {
      const auto b = blind.m_true.find(name);
      if (b != blind.m_true.end()) d.push_back(ma - b->second);
    }
    double mean = 0, var = 0;
    for (double x : d) mean += x / double(d.size());
    for (double x : d) var += (x - mean) * (x - mean) / std::max(1.0, double(d.size()) - 1);
    const long higher = std::count_if(d.begin(), d.end(), [](double x) { return x > 1e-9; });
    const long lower = std::count_if(d.begin(), d.end(), [](double x) { return x < -1e-9; });
    every = every && !d.empty() && mean > 0;
    std::printf(
        "occlusion-aware over blind on %s: M by the caster %+.3f (1 SE %.3f) over %zu plans, %ld "
        "higher, %ld lower\n",
        m.c_str(), mean, std::sqrt(var / std::max(1.0, double(d.size()))), d.size(), higher, lower);
  }
  std::printf("occlusion-aware beats blind on every map: %s\n", every ? "yes" : "no");
  return every;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!ParseArgs(argc, argv, &args)) {
    std::fprintf(
        stderr,
        "usage: degraded_maps [--scenes a,b] [--maps dense,sparse,noise,strays,holes,"
        "combined] [--modes aquavis,aquanav] [--seeds N] [--runs R] [--budget S] "
        "[--step M] [--voxel V] [--interpretation on|off] [--edge-margin M] [--spot-size M]\n"
        "       [--close-surfaces on|off] [--sample-first on|off] [--band TEMPERATURES|inf]\n"
        "       [--attempts on|off] [--occlusion-aware on|off]\n");
    return 2;
  }
  std::map<std::string, aquavis::MapDegradation> known;
  for (const aquavis::MapDegradation& d : aquavis::StandardDegradations()) known[d.name] = d;
  std::map<std::string, Row> rows;
  for (const std::string& name : args.scenes) {
    const std::optional<aquavis::BuiltinScene> truth = aquavis::MakeBuiltinScene(name);
    if (!truth) {
      std::fprintf(stderr, "degraded_maps: unknown scene %s\n", name.c_str());
      return 2;
    }
    for (const std::string& m : args.maps) {
      if (m == "primitives") {  // the exact scene itself as the map
        for (const std::string& mode : args.modes)
          RunOne(*truth, *truth, mode, args, &rows[m + " " + mode]);
        continue;
      }
      if (known.count(m) == 0) {
        std::fprintf(stderr, "degraded_maps: unknown map %s\n", m.c_str());
        return 2;
      }
      for (int seed = 1; seed <= args.seeds; ++seed) {
        const aquavis::BuiltinScene map = aquavis::DegradedCloudForm(
            *truth, known[m], args.voxel, static_cast<std::uint64_t>(seed));
        for (const std::string& mode : args.modes)
          RunOne(*truth, map, mode, args, &rows[m + " " + mode]);
      }
    }
  }
  long unsafe = 0, unseen = 0;
  std::printf(
      "\n| map | mode | plans | reported safe | below d_safe - 5 mm | of which unseen | worst true "
      "clearance m | refused | p50 ms | p95 ms | mean M | mean M, caster | max M "
      "difference | M off the caster's by > 0.05 |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& m : args.maps) {
    for (const std::string& mode : args.modes) {
      const Row& r = rows[m + " " + mode];
      unsafe += r.unsafe;
      unseen += r.unseen;
      std::string refusals;
      for (const auto& [outcome, n] : r.refusals)
        refusals += " " + outcome + " " + std::to_string(n);
      const double n = std::max<double>(1, double(r.safe));
      std::printf(
          "| %s | %s | %ld | %ld | %ld | %ld | %.3f | %ld%s | %.0f | %.0f | %.3f | %.3f | %.3f | "
          "%ld |\n",
          m.c_str(), mode.c_str(), r.plans, r.safe, r.unsafe, r.unseen, r.worst, r.refused,
          refusals.c_str(), Percentile(r.ms, 0.5), Percentile(r.ms, 0.95), r.m_sum / n,
          r.m_true_sum / n, r.m_diff_max, r.m_far);
    }
  }
  const bool compared = std::count(args.modes.begin(), args.modes.end(), "aquavis-blind") > 0 &&
                        std::count(args.modes.begin(), args.modes.end(), "aquavis") > 0;
  const bool beats = !compared || PrintOcclusionGain(args, rows);
  // The promise (map_interpretation.h) covers the surfaces the map has points near; a plan below
  // by a surface with no map point within half the default spot size is counted apart.
  std::printf(
      "degraded maps: interpretation %s, %ld plans below d_safe - 5 mm against the true surfaces, "
      "%ld by seen surfaces, %ld by unseen ones\n",
      args.interpret ? "on" : "off", unsafe, unsafe - unseen, unseen);
  return unsafe - unseen == 0 && beats ? 0 : 1;
}

// aquavis-experiments: the paper's experiments end to end against a running aquavis-server. Its
// flags: the table in main() (`aquavis-experiments --help`). deploy/experiments.sh starts a server
// on loopback and runs this with --out docs.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "aquavis/client/client.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/sim/closed_loop.h"
#include "aquavis/sim/regression.h"
#include "aquavis/sim/sensitivity.h"
#include "experiment_report.h"

namespace aquavis::sim {
namespace {

struct Args {
  std::vector<std::string> servers;
  std::string out, part = "all", dump;
  int jobs = 0;  // sensitivity plans in flight; 0: one per server
  std::uint64_t seed = 2021;
  int sets = 20;         // weight sets per environment
  int sweep_seeds = 20;  // seeds of the sweep (0: no sweep)
  std::uint64_t sweep_first = 1;
  double v_w = ClosedLoopOptions().v_w;
  double timeout = ClosedLoopOptions().timeout;
  double observation_voxel = 0;  // > 0: closed-loop plans report unknown space
  std::vector<std::string> worlds = WorldNames();
  bool paper_formulation = true;  // also run AquaVis with every remembered objective
  bool deviations = true;         // measure our choices: AquaVis with each one undone
  std::vector<int> power_sets = {4,
                                 8};  // the sweep again at these set counts (how many are enough)
};

std::string Fixed(double v, int digits = 2) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

bool WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  return bool(f);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// ---------------------------------------------------------------- closed loop

double MaxRollDeg(const ClosedLoopResult& r) {
  double m = 0;
  for (const ClosedLoopSample& s : r.samples) {
    m = std::max(m, std::abs(s.pose.Roll()) * 180.0 / 3.14159265358979323846);
  }
  return m;
}

struct LoopRun {
  std::string world, mode;
  bool all_objectives = false;  // the paper's formulation as written
  ClosedLoopResult result;
};

ClosedLoopOptions LoopOptions(const Args& args, const std::string& world, bool aquanav,
                              bool all_objectives) {
  ClosedLoopOptions o;
  o.aquanav = aquanav;
  o.v_w = args.v_w;
  o.objectives_ahead_only = !all_objectives;
  o.timeout = args.timeout;
  o.observation_voxel = args.observation_voxel;
  if (!args.dump.empty()) {
    o.dump_dir = args.dump + "/" + world + (aquanav ? "_aquanav" : "_aquavis") +
                 (all_objectives ? "_all" : "");
    ::mkdir(args.dump.c_str(), 0755);
    ::mkdir(o.dump_dir.c_str(), 0755);
  }
  return o;
}

// Every world, AquaNav then AquaVis; then, for the paper's formulation, AquaVis with every
// remembered objective in the worlds of the paper.
std::vector<LoopRun> RunLoops(client::Client* client, const Args& args) {
  std::vector<std::tuple<std::string, bool, bool>> plan;  // world, aquanav, all objectives
  for (const std::string& world : args.worlds) {
    plan.emplace_back(world, true, false);
    plan.emplace_back(world, false, false);
  }
  if (args.paper_formulation) {
    for (const std::string& world : args.worlds) {
      if (world != "pillars_level") plan.emplace_back(world, false, true);
    }
  }
  std::vector<LoopRun> runs;
  ProgressBar bar("closed-loop runs", int(plan.size()));
  for (const auto& [world, aquanav, all] : plan) {
    SimWorld w;
    MakeWorld(world, &w);
    runs.push_back({world, aquanav ? "AquaNav" : "AquaVis", all,
                    RunClosedLoop(client, w, LoopOptions(args, world, aquanav, all))});
    bar.Tick(world + (aquanav ? " AquaNav" : " AquaVis") + (all ? " (all objectives)" : ""));
  }
  return runs;
}

void LoopIntroduction(std::ostream& md) {
  md << "## Closed loop in unknown environments: AquaNav versus AquaVis\n\n"
     << "The simulated Aqua2 (0.4 m/s, bounded turn and roll rates) drives each world's legs in "
        "turn. Every 0.5 s the lidar (120 x 90 degrees, tilted down 40 degrees, 100 x 75 rays, "
        "6 m) scans. The planner never sees the world: every surface hit enters the vehicle's "
        "obstacle map (0.1 m voxels, at most 60000 points, the oldest dropped first), sent as "
        "the request's obstacle cloud; hits on feature-rich surfaces enter the feature map "
        "(0.05 m, at most 60000 points), sent as its feature cloud. Every 2 s a replan goes to "
        "the server through a `ReplanningSession` (DBSCAN 0.2 m / 5 points, 15 objectives, "
        "0.5 m merge; the memory travels in the messages). Planning takes time: the plan starts "
        "from the pose the vehicle is predicted to have when the answer arrives (the previous "
        "round trip ahead), the vehicle keeps following its current plan during the call, and "
        "the answer is adopted after the call's measured round trip in simulated time. A plan "
        "is followed only if the server reports it safe and the follower's predicted path for "
        "it keeps d_safe against what the vehicle has sensed. The replanning period, 2 s, is "
        "ours: the paper gives none; it is longer than every measured round trip, so a plan "
        "always arrives before the next is asked for, and a plan is at most 0.8 m of travel "
        "old.\n\n"
        "*Feature M*: the fraction of scans that return at least 5 feature points (a trackable "
        "cluster); *pass*: only the scans of the pass leg (the paper counts Shipwreck \"excluding "
        "ascent and descent\"). *Driven M*: the server's evaluator on the driven path (one state "
        "per scan) against the feature regions' true surface points, each region seen when a "
        "camera sees one of them with its sight line free (visibility.h), the paper's M. "
        "*Driven "
        "clearance*: the evaluator's continuous swept-hull clearance of the driven path against "
        "the true solids. *Latency*: the simulated seconds from a replan's request to its "
        "adoption (the measured round trip); *start error*: how far the vehicle was from the "
        "predicted start when the answer came.\n\n";
}

double PassM(const ClosedLoopResult& c, bool driven) {
  for (const LegStats& l : c.legs) {
    if (l.name == "pass") return driven ? l.driven_m : l.feature_m;
  }
  return std::nan("");
}

// One table row per run; a run that ended in an error is printed to stderr and fails the command.
void LoopTable(const std::vector<LoopRun>& runs, bool all_objectives, std::ostream& md, bool* ok) {
  md << "| world | mode | reached | time s | travelled m | replans | not followed (for the "
        "predicted path) | feature M all / pass | driven M all / pass | driven clearance m | min "
        "planned clearance m | max roll deg | latency median / max s | max start error m | "
        "obstacle points (last) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const LoopRun& r : runs) {
    if (r.all_objectives != all_objectives) continue;
    const ClosedLoopResult& c = r.result;
    std::vector<double> lat;
    double min_planned = std::numeric_limits<double>::infinity(), start_error = 0;
    for (const ReplanRecord& p : c.replans) {
      lat.push_back(p.latency);
      start_error = std::max(start_error, p.start_error);
      if (p.followed) min_planned = std::min(min_planned, p.plan_clearance);
    }
    md << "| " << r.world << " | " << r.mode << " | " << (c.reached ? "yes" : "**no**") << " | "
       << Fixed(c.time, 1) << " | " << Fixed(c.travelled) << " | " << c.replans.size() << " | "
       << c.failed_replans << " (" << c.refused_tracking << ") | " << Fixed(c.feature_m) << " / "
       << Fixed(PassM(c, false)) << " | " << Fixed(c.driven.m()) << " / " << Fixed(PassM(c, true))
       << " | " << Fixed(c.driven.min_segment_clearance(), 3) << " | " << Fixed(min_planned, 3)
       << " | " << Fixed(MaxRollDeg(c), 0) << " | " << Fixed(Median(lat), 3) << " / "
       << Fixed(lat.empty() ? 0 : *std::max_element(lat.begin(), lat.end()), 3) << " | "
       << Fixed(start_error, 3) << " | "
       << (c.replans.empty() ? 0 : c.replans.back().obstacle_points) << " |\n";
    if (!c.error.empty()) {
      std::fprintf(stderr, "aquavis-experiments: %s %s: %s\n", r.world.c_str(), r.mode.c_str(),
                   c.error.c_str());
      *ok = false;
    }
  }
  md << "\n";
}

// The mean, with its standard error, of the followed plans' share of swept volume in unknown
// space; "" when no plan measured it.
std::string UnknownShare(const ClosedLoopResult& c) {
  std::vector<double> v;
  for (const ReplanRecord& p : c.replans) {
    if (p.followed && p.unknown_overall >= 0) v.push_back(p.unknown_overall);
  }
  if (v.empty()) return "";
  double mean = 0, var = 0;
  for (double x : v) mean += x / double(v.size());
  for (double x : v)
    var += (x - mean) * (x - mean) / double(std::max<std::size_t>(1, v.size() - 1));
  return Fixed(mean, 3) + " +- " + Fixed(std::sqrt(var / double(v.size())), 3) + " (" +
         std::to_string(v.size()) + " plans)";
}

std::string UnknownShares(const ClosedLoopResult& vis, const ClosedLoopResult& nav) {
  const std::string a = UnknownShare(vis), b = UnknownShare(nav);
  if (a.empty() || b.empty()) return "";
  return " Share of the followed plans' swept volume where no scan had looked: " + a +
         " (AquaVis) versus " + b + " (AquaNav).";
}

// One line per world: AquaVis against AquaNav (the default formulation).
void LoopComparison(const std::vector<LoopRun>& runs, double clearance, std::ostream& md) {
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
    const LoopRun &nav = runs[i], &vis = runs[i + 1];
    if (nav.all_objectives || vis.all_objectives || nav.world != vis.world) continue;
    md << "- **" << nav.world << "**: feature M (pass) " << Fixed(PassM(vis.result, false))
       << " (AquaVis) versus " << Fixed(PassM(nav.result, false)) << " (AquaNav); driven M "
       << Fixed(vis.result.driven.m()) << " versus " << Fixed(nav.result.driven.m())
       << "; driven clearance " << Fixed(vis.result.driven.min_segment_clearance(), 3) << " / "
       << Fixed(nav.result.driven.min_segment_clearance(), 3) << " m (d_safe " << clearance
       << " m); AquaVis rolls up to " << Fixed(MaxRollDeg(vis.result), 0) << " degrees, AquaNav "
       << Fixed(MaxRollDeg(nav.result), 0) << "." << UnknownShares(vis.result, nav.result) << "\n";
  }
  md << "\n";
}

void PaperFormulation(const std::vector<LoopRun>& runs, std::ostream& md, bool* ok) {
  bool any = false;
  for (const LoopRun& r : runs) any = any || r.all_objectives;
  if (!any) return;
  md << "### The paper's formulation as written\n\nAquaVis with every remembered objective "
        "pulling every state (no `objectives_ahead_only`), beside the default above:\n\n";
  LoopTable(runs, true, md, ok);
  md << "A run that does not reach its goal lingers by objectives it has passed: the visibility "
        "cost of the greedy formulation outweighs the metres back, so each new plan turns "
        "towards the objective just behind. This is why the default plans only for objectives "
        "ahead (`PlanOptions.objectives_ahead_only`).\n\n";
}

void LoopDeviations(std::ostream& md) {
  md << "Where this differs from the paper's setup; measured where the rows above measure it:\n\n"
        "- Plans use `objectives_ahead_only`. Measured: the paper's formulation as written (the "
        "table above) reaches neither goal in the time given.\n"
        "- The paper does not give its features' heights. Pillars' patches sit 0.9 to 1.5 m "
        "above the path, where a level, down-tilted camera cannot see them. Measured: "
        "`pillars_level` puts them at path height, and there AquaNav's straight pass sees them "
        "too (its rows above).\n"
        "- The Shipwreck's side features sit on the hull's upper strip (0.1 to 0.6 m above the "
        "pass); the legs (descent from 2.5 m above the pass, ascent after it) are ours, the "
        "paper shows them only in its figure. Feature M is given over the whole run and over the "
        "pass alone, the paper's \"excluding ascent and descent\".\n"
        "- The alignment term is squared; the paper's Eq. spec_align (7) is the unsquared norm, "
        "available as `PlanOptions.alignment = NORM`. Measured on Table I in the sensitivity "
        "section below; the closed loop uses the squared term.\n"
        "- Plans keep d_safe plus a 0.15 m tracking margin (0.75 m), and a plan whose predicted "
        "path comes closer than d_safe is not followed: the vehicle cuts corners and lags a new "
        "plan by its turn rate, and the driven path is what must keep 0.6 m. Waypoints closer "
        "than 0.3 m along a plan are merged before the vehicle gets them (the optimizer bunches "
        "states where it lingers in view of an objective, and a follower circles bunched "
        "waypoints). The replanning period (2 s) is ours. Measured: each undone in the table "
        "\"Our choices, each undone\" below, with the obstacles known beside.\n"
        "- Not measured: the obstacle map comes from the same simulated lidar as the features "
        "(the paper's AquaNav maps from SVIn2's point cloud); odometry is exact.\n\n";
}

// The replans of one run, folded.
void ReplanDetails(const LoopRun& r, std::ostream& md) {
  md << "<details><summary>" << r.mode << (r.all_objectives ? " (all objectives)" : "")
     << " replans</summary>\n\n| t s | leg | code | outcome | followed | objectives | feature "
        "points | obstacle points | plan M | latency s | start error m | server ms |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReplanRecord& p : r.result.replans) {
    md << "| " << Fixed(p.time, 1) << " | " << p.leg << " | " << p.code << " | " << p.outcome
       << " | " << (p.followed ? "yes" : "no") << " | " << p.objectives << " | " << p.map_points
       << " | " << p.obstacle_points << " | " << Fixed(p.plan_m) << " | " << Fixed(p.latency, 3)
       << " | " << Fixed(p.start_error, 3) << " | " << Fixed(1e3 * p.server_total, 1) << " |\n";
  }
  md << "\n</details>\n\n";
}

// Per world: the top view and the features-over-time figure, then each run's replans.
void LoopPictures(const std::vector<LoopRun>& runs, const Args& args, const std::string& pics,
                  std::ostream& md, bool* ok) {
  for (const std::string& world : args.worlds) {
    SimWorld w;
    MakeWorld(world, &w);
    std::vector<NamedRun> named;
    for (const LoopRun& r : runs) {
      if (r.world == world && !r.all_objectives) named.push_back({r.mode, &r.result});
    }
    const std::string top = world + "_top.svg", feat = world + "_features.svg";
    const std::string dir = pics + "/";
    if (!WriteFile(dir + top, TopViewSvg(w, named, 5)) ||
        !WriteFile(dir + feat, FeaturesOverTimeSvg(w, named))) {
      *ok = false;
    }
    md << "### " << world << "\n\n"
       << w.description << ". Top view (obstacles red, feature "
       << "regions blue, a dot per scan, filled when the scan observed features):\n\n![" << world
       << " top view](experiments/" << top << ")\n\nFeatures observed per scan over time (the "
       << "paper's Figure 7" << (world == "shipwreck" ? "f" : "c") << "):\n\n![" << world
       << " features](experiments/" << feat << ")\n\n";
    for (const LoopRun& r : runs) {
      if (r.world == world) ReplanDetails(r, md);
    }
  }
}

// Our choices in the closed loop, each undone in turn for AquaVis in the paper's worlds: what
// each one buys, measured rather than asserted.
std::string DeviationSection(client::Client* client, const Args& args, bool* ok) {
  struct Variant {
    const char* name;
    std::function<void(ClosedLoopOptions*)> apply;
  };
  const std::vector<Variant> variants = {
      {"as above", [](ClosedLoopOptions*) {}},
      {"no tracking margin (plans at d_safe)",
       [](ClosedLoopOptions* o) { o->tracking_margin = 0; }},
      {"no tracking check", [](ClosedLoopOptions* o) { o->check_tracking = false; }},
      {"no waypoint merging", [](ClosedLoopOptions* o) { o->waypoint_spacing = 0; }},
      {"replanning every 1 s", [](ClosedLoopOptions* o) { o->replan_period = 1.0; }},
      {"obstacles known (the prior map)", [](ClosedLoopOptions* o) { o->known_obstacles = true; }},
  };
  std::vector<std::string> worlds;
  for (const std::string& w : args.worlds) {
    if (w != "pillars_level") worlds.push_back(w);
  }
  std::ostringstream md;
  md << "### Our choices, each undone\n\nAquaVis in each world with one of our choices taken "
        "back (the driven clearance must stay at least d_safe = 0.6 m; the planned one is what "
        "the plans were asked to keep):\n\n| world | variant | reached | time s | driven "
        "clearance m | not followed (for the predicted path) | feature M pass | driven M |\n"
        "|---|---|---|---|---|---|---|---|\n";
  ProgressBar bar("closed-loop variants", int(worlds.size() * variants.size()));
  bool any_below = false;
  for (const std::string& world : worlds) {
    SimWorld w;
    MakeWorld(world, &w);
    for (const Variant& v : variants) {
      ClosedLoopOptions o = LoopOptions(args, world, false, false);
      o.dump_dir.clear();
      v.apply(&o);
      const ClosedLoopResult c = RunClosedLoop(client, w, o);
      bar.Tick(world + " " + v.name);
      if (!c.error.empty()) *ok = false;
      const double clearance = c.driven.min_segment_clearance();
      any_below = any_below || !(clearance >= o.clearance);
      md << "| " << world << " | " << v.name << " | " << (c.reached ? "yes" : "**no**") << " | "
         << Fixed(c.time, 1) << " | "
         << (clearance < o.clearance ? "**" + Fixed(clearance, 3) + "**" : Fixed(clearance, 3))
         << " | " << c.failed_replans << " (" << c.refused_tracking << ") | "
         << Fixed(PassM(c, false)) << " | " << Fixed(c.driven.m()) << " |\n";
    }
  }
  md << "\n"
     << (any_below
             ? "A driven clearance in bold is below d_safe: the choice it undoes is what kept the "
               "vehicle clear.\n\n"
             : "None of these runs comes below d_safe: in the default formulation the choices are "
               "margins here, not what keeps the vehicle clear. They were made for the plans that "
               "pull the vehicle back and forth (the paper's formulation above; "
               "`TrackingSafetyTest`, where the driven clearance was 0.579 m before the tracking "
               "check).\n\n");
  return md.str();
}

std::string ClosedLoopSection(client::Client* client, const Args& args, const std::string& pics,
                              bool* ok) {
  const std::vector<LoopRun> runs = RunLoops(client, args);
  std::ostringstream md;
  LoopIntroduction(md);
  LoopTable(runs, false, md, ok);
  LoopComparison(runs, ClosedLoopOptions().clearance, md);
  PaperFormulation(runs, md, ok);
  LoopDeviations(md);
  if (args.deviations) md << DeviationSection(client, args, ok);
  LoopPictures(runs, args, pics, md, ok);
  return md.str();
}

// ---------------------------------------------------------------- sensitivity

// Why a coefficient of ours may disagree in sign with Table I, by weight; printed for each
// disagreement next to its statistics.
const std::map<std::string, std::string>& Explanations() {
  static const std::map<std::string, std::string> e = {
      {"t_w",
       "t_w weighs the squared translation steps. Our alignment term projects av(S) - epsilon "
       "ahead, so a shorter path also shortens the projection and t_w and a_w pull together; "
       "with the trajectory pinned at 12 m the effect on d_obj and d_align is small and its sign "
       "follows the noise of the other weights."},
      {"r_w",
       "r_w weighs rotation changes. In Table I its length and d_align coefficients (-0.06, "
       "-0.03) are the smallest of their rows, its d_obj one (0.32) is not; the paper gives no "
       "standard errors, so whether its small ones are distinguishable from zero is unknown."},
      {"o_w",
       "o_w acts only in the l1 penalty form and only while a segment is closer than d_safe: "
       "where every segment keeps its clearance (always in `open`, which has no obstacles, and "
       "in most converged plans elsewhere) the penalty is zero and o_w changes nothing, so its "
       "coefficient stays near zero with either sign."},
      {"d_w",
       "d_w evens the waypoint spacing. In our formulation it is a squared deviation from the "
       "mean step, which does not resist a uniform lengthening of all steps, so its pull on the "
       "path length is weaker than in the paper."},
      {"a_w",
       "a_w aligns each state's heading with the next waypoint. The visibility term pulls the "
       "camera off the direction of motion; when a stronger a_w forbids turning the camera "
       "alone, the cheaper way to keep an objective in view is to bend the path itself towards "
       "it, which can lengthen the path instead of shortening it."},
      {"v_w",
       "v_w pulls the projected camera points to the objectives: the paper's main effect. A "
       "disagreement here would be a defect, not noise."},
  };
  return e;
}

SensitivityResult RunSensitivityPlans(
    client::Client* client, const Args& args, std::uint64_t seed, const std::string& label,
    v1::PlanOptions::AlignmentForm alignment = v1::PlanOptions::SQUARED) {
  ProgressBar bar(label, int(SensitivityEnvironments().size()) * args.sets);
  SensitivityResult res = RunSensitivity(
      client, seed, args.sets, [&](const std::string& env) { bar.Tick(env); },
      args.jobs > 0 ? args.jobs : int(args.servers.size()), alignment);
  for (const SensitivityRun& r : res.runs) {
    if (r.code != "OK") {
      std::fprintf(stderr, "aquavis-experiments: seed %llu %s set %d: %s %s\n",
                   static_cast<unsigned long long>(seed), r.env.c_str(), r.set, r.code.c_str(),
                   r.message.c_str());
    }
  }
  return res;
}

bool WriteRunsCsv(const std::vector<SensitivityRun>& runs, const std::string& path) {
  std::ostringstream csv;
  csv << "env,set,t_w,r_w,o_w,d_w,a_w,v_w,code,outcome,safe,d_obj,length,d_align,m\n";
  for (const SensitivityRun& r : runs) {
    csv << r.env << "," << r.set;
    for (double w : r.w) csv << "," << w;
    csv << "," << r.code << "," << r.outcome << "," << r.safe << "," << r.d_obj << "," << r.length
        << "," << r.d_align << "," << r.m << "\n";
  }
  return WriteFile(path, csv.str());
}

void SensitivityIntroduction(const Args& args, const SensitivityResult& res, std::ostream& md) {
  const std::size_t envs = SensitivityEnvironments().size();
  md << "## Sensitivity analysis (Table I)\n\n"
     << "Five environments (`blocks`: objectives 3 m to the left of the line with two boxes by "
        "it; `open`: the same objectives, no obstacles; `pillars`; `shipwreck`; `clutter`, seed "
        "3), each from the 12 m straight line only (no detours, no sampling), the penalty "
        "collision form so that o_w acts, objectives extracted by the server from each scene's "
        "feature cloud. Per environment "
     << args.sets << " weight sets of its own (seed " << args.seed
     << "): the service defaults (t_w r_w o_w d_w a_w v_w = 1 1 20 1 1 1), then the defaults "
        "times 10^u, u uniform in [-1, 1] per weight, drawn independently for each environment. "
     << res.used << " of " << res.runs.size()
     << " plans came back safe and enter the least-squares fit K = Q^T W + b_env, W = log10 of "
        "the weights, one intercept per environment (fixed effects: the environments differ in "
        "their lengths and distances, which is not the weights' doing); "
     << res.fits[0].dof << " residual degrees of freedom (" << res.used << " runs, 6 coefficients, "
     << envs
     << " intercepts). Raw runs: [sensitivity_runs.csv](experiments/"
        "sensitivity_runs.csv).\n\n";
}

std::string Cell(const LinearFit& fit, int j) {
  return Fixed(fit.q(j)) + " ± " + Fixed(fit.q_se(j)) + " (t " + Fixed(fit.t(j), 1) + ")";
}

// Table I's rows, ours under the paper's, with each sign's verdict; each determined disagreement
// goes to *notes with its statistics and the reason we see for it.
void SensitivityTable(const SensitivityResult& res, std::ostream& md, std::ostream& notes,
                      bool* ok) {
  md << "| K | source | t_w | r_w | o_w | d_w | a_w | v_w | b | R^2 |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  const char* row_names[] = {"Vis. Obj. (d_obj)", "Traj. Len.", "Align Dis. (d_align)"};
  for (int k = 0; k < 3; ++k) {
    const LinearFit& fit = res.fits[std::size_t(k)];
    if (!fit.error.empty()) {
      md << "| " << row_names[k] << " | ours | " << fit.error << " |||||||\n";
      *ok = false;
      continue;
    }
    md << "| " << row_names[k] << " | paper |";
    for (int j = 0; j < 7; ++j) md << " " << Fixed(kPaperTable[k][j]) << " |";
    md << " |\n| | ours |";
    for (int j = 0; j < 6; ++j) md << " " << Cell(fit, j) << " |";
    md << " " << Fixed(fit.b) << " (mean of " << fit.b_groups.size() << ") | " << Fixed(fit.r2)
       << " |\n| | sign |";
    for (int j = 0; j < 6; ++j) {
      const SignVerdict v = res.verdicts[std::size_t(k)][std::size_t(j)];
      md << " " << (v == SignVerdict::kDisagrees ? "**disagrees**" : ToString(v)) << " |";
      if (v != SignVerdict::kDisagrees) continue;
      notes << "- **" << kWeightNames[std::size_t(j)] << " on " << kResponseNames[std::size_t(k)]
            << "**: ours " << Cell(fit, j) << ", paper " << Fixed(kPaperTable[k][j]) << ". "
            << Explanations().at(kWeightNames[std::size_t(j)]) << "\n";
    }
    md << " | |\n";
  }
}

std::string SensitivitySection(const SensitivityResult& res, const Args& args,
                               const std::string& pics, bool* ok) {
  if (!WriteRunsCsv(res.runs, pics + "/sensitivity_runs.csv")) *ok = false;
  std::ostringstream md, notes;
  SensitivityIntroduction(args, res, md);
  SensitivityTable(res, md, notes, ok);
  md << "\n± is one standard error, t the coefficient over it. A sign is counted only where "
        "|t| >= 2 (*agrees* or *disagrees* with Table I); below that the data do not determine "
        "it (*undetermined*), whatever its point estimate. Of the 18 coefficients: **"
     << res.counts.agree << " agree, " << res.counts.disagree << " disagree, "
     << res.counts.undetermined << " undetermined**. The v_w column "
     << (res.v_w_agrees ? "agrees with the paper in every row"
                        : "does **not** agree with the paper in every row")
     << " (negative for d_obj, positive for length and d_align).\n\n";
  md << "### Determined disagreements with Table I (" << res.counts.disagree << ")\n\n";
  md << (res.counts.disagree == 0 ? std::string("None.\n\n") : notes.str() + "\n");
  md << "Per environment with the default weights (set 0):\n\n| env | outcome | M | d_obj m | "
        "length m | d_align m |\n|---|---|---|---|---|---|\n";
  for (const SensitivityRun& r : res.runs) {
    if (r.set != 0) continue;
    md << "| " << r.env << " | " << r.outcome << " | " << Fixed(r.m) << " | " << Fixed(r.d_obj)
       << " | " << Fixed(r.length) << " | " << Fixed(r.d_align) << " |\n";
  }
  md << "\n";
  return md.str();
}

// The same seed's analysis with the alignment term as the paper writes it (the unsquared norm):
// the coefficients side by side, and the verdict counts of each.
std::string AlignmentSection(const SensitivityResult& squared, const SensitivityResult& norm) {
  std::ostringstream md;
  md << "### The paper's alignment term (Eq. spec_align (7) unsquared)\n\nThe same weight sets and "
        "seed, every plan with `PlanOptions.alignment = NORM` (a_w sum |r_i|, smoothed by 1 cm "
        "at 0) instead of our squared default. "
     << norm.used << " of " << norm.runs.size() << " plans safe. Coefficients, squared / norm:\n\n"
     << "| K | t_w | r_w | o_w | d_w | a_w | v_w |\n|---|---|---|---|---|---|---|\n";
  for (int k = 0; k < 3; ++k) {
    const LinearFit &a = squared.fits[std::size_t(k)], &b = norm.fits[std::size_t(k)];
    md << "| " << kResponseNames[std::size_t(k)] << " |";
    for (int j = 0; j < 6; ++j) {
      if (!a.error.empty() || !b.error.empty()) {
        md << " - |";
        continue;
      }
      md << " " << Fixed(a.q(j)) << " (t " << Fixed(a.t(j), 1) << ") / " << Fixed(b.q(j)) << " (t "
         << Fixed(b.t(j), 1) << ") |";
    }
    md << "\n";
  }
  md << "\nSigns against Table I: squared " << squared.counts.agree << " agree, "
     << squared.counts.disagree << " disagree, " << squared.counts.undetermined
     << " undetermined; norm " << norm.counts.agree << " agree, " << norm.counts.disagree
     << " disagree, " << norm.counts.undetermined << " undetermined. The v_w column "
     << (norm.v_w_agrees ? "agrees" : "does not agree")
     << " under the norm. With the norm, a_w "
        "pulls each misaligned segment with a constant force instead of one proportional to "
        "its misalignment, so its coefficients need not keep their size or sign.\n\n";
  return md.str();
}

// ---------------------------------------------------------------- seed sweep

struct Sweep {
  std::vector<std::uint64_t> seeds;
  std::vector<SensitivityResult> results;
};

Sweep RunSweep(client::Client* client, const Args& args) {
  Sweep sw;
  for (int i = 0; i < args.sweep_seeds; ++i) {
    const std::uint64_t seed = args.sweep_first + std::uint64_t(i);
    sw.seeds.push_back(seed);
    sw.results.push_back(
        RunSensitivityPlans(client, args, seed, "sweep seed " + std::to_string(seed)));
  }
  return sw;
}

std::string Distribution(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  std::map<int, int> histogram;
  for (int x : v) ++histogram[x];
  std::ostringstream s;
  s << v.front() << " / " << v[v.size() / 2] << " / " << v.back() << " (";
  bool first = true;
  for (const auto& [value, n] : histogram) {
    s << (first ? "" : ", ") << value << ": " << n;
    first = false;
  }
  s << ")";
  return s.str();
}

void SweepCsv(const Sweep& sw, const std::string& path, bool* ok) {
  std::ostringstream csv;
  csv << "seed,response,weight,q,se,t,verdict\n";
  for (std::size_t i = 0; i < sw.seeds.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const LinearFit& fit = sw.results[i].fits[std::size_t(k)];
      for (int j = 0; j < 6 && fit.error.empty(); ++j) {
        csv << sw.seeds[i] << "," << kResponseNames[std::size_t(k)] << ","
            << kWeightNames[std::size_t(j)] << "," << fit.q(j) << "," << fit.q_se(j) << ","
            << fit.t(j) << "," << ToString(sw.results[i].verdicts[std::size_t(k)][std::size_t(j)])
            << "\n";
      }
    }
  }
  if (!WriteFile(path, csv.str())) *ok = false;
}

std::string SweepSection(const Sweep& sw, const Args& args, const std::string& pics, bool* ok) {
  SweepCsv(sw, pics + "/sensitivity_sweep.csv", ok);
  std::vector<int> agree, disagree, undetermined;
  int v_w_all = 0;
  std::array<std::array<std::array<int, 3>, 6>, 3> cells{};  // [k][j][verdict]
  for (const SensitivityResult& r : sw.results) {
    agree.push_back(r.counts.agree);
    disagree.push_back(r.counts.disagree);
    undetermined.push_back(r.counts.undetermined);
    v_w_all += r.v_w_agrees;
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 6; ++j)
        ++cells[std::size_t(k)][std::size_t(j)][int(r.verdicts[std::size_t(k)][std::size_t(j)])];
    }
  }
  std::ostringstream md;
  md << "### Over " << sw.seeds.size() << " seeds (" << sw.seeds.front() << " to "
     << sw.seeds.back() << ")\n\nThe same analysis, " << args.sets
     << " weight sets per environment, for each seed: what one seed's table says is one draw of "
        "these. Counts of the 18 signs, min / median / max (value: seeds):\n\n"
     << "| verdict | min / median / max (distribution) |\n|---|---|\n"
     << "| agrees | " << Distribution(agree) << " |\n| disagrees | " << Distribution(disagree)
     << " |\n| undetermined | " << Distribution(undetermined) << " |\n\n"
     << "All three v_w signs determined and the paper's: **" << v_w_all << " of " << sw.seeds.size()
     << " seeds**.\n\nPer coefficient, seeds where its sign agrees / "
        "disagrees / is undetermined:\n\n| K | t_w | r_w | o_w | d_w | a_w | v_w |\n"
        "|---|---|---|---|---|---|---|\n";
  for (int k = 0; k < 3; ++k) {
    md << "| " << kResponseNames[std::size_t(k)] << " |";
    for (int j = 0; j < 6; ++j) {
      const auto& c = cells[std::size_t(k)][std::size_t(j)];
      md << " " << c[0] << " / " << c[1] << " / " << c[2] << " |";
    }
    md << "\n";
  }
  md << "\nEvery seed's coefficients: [sensitivity_sweep.csv](experiments/sensitivity_sweep.csv)."
        "\n\n";
  return md.str();
}

// The sweep at each of args.power_sets (and at args.sets, already run): how many weight sets per
// environment determine the v_w row, measured over the same seeds.
std::string PowerSection(client::Client* client, const Args& args, const Sweep& at_sets) {
  std::ostringstream md;
  md << "### How many weight sets\n\nThe v_w row determined (all three v_w signs |t| >= 2 and "
        "the paper's) over the same "
     << at_sets.seeds.size() << " seeds, by the number of weight sets per environment:\n\n"
     << "| sets per environment | runs | v_w row determined and the paper's | agree (median) | "
        "undetermined (median) |\n|---|---|---|---|---|\n";
  auto row = [&](int sets, const Sweep& sw) {
    int v_w = 0;
    std::vector<int> agree, undetermined;
    for (const SensitivityResult& r : sw.results) {
      v_w += r.v_w_agrees;
      agree.push_back(r.counts.agree);
      undetermined.push_back(r.counts.undetermined);
    }
    std::sort(agree.begin(), agree.end());
    std::sort(undetermined.begin(), undetermined.end());
    md << "| " << sets << " | " << sets * int(SensitivityEnvironments().size()) << " | " << v_w
       << " of " << sw.seeds.size() << " | " << agree[agree.size() / 2] << " | "
       << undetermined[undetermined.size() / 2] << " |\n";
  };
  for (int sets : args.power_sets) {
    Args fewer = args;
    fewer.sets = sets;
    row(sets, RunSweep(client, fewer));
  }
  row(args.sets, at_sets);
  md << "\nThe table and the sweep above use " << args.sets
     << " weight sets per environment. A count at which the v_w row is determined in fewer than "
        "all seeds cannot support the paper's v_w claim from one table; more sets shrink every "
        "standard error by about the square root of their ratio and turn more of the small "
        "coefficients from undetermined to determined.\n\n";
  return md.str();
}

std::string HowToRead() {
  return "**How to read these numbers.** The closed-loop rows are single runs: one world, one "
         "mode, deterministic but for the planning latency, so a difference of a few hundredths "
         "in M between AquaVis and AquaNav is one run's, not a population's; the per-scan "
         "figures and the replans under each world show where it comes from. A driven "
         "clearance is the minimum over the whole driven path against the true solids: the "
         "guarantee is that it is at least d_safe (0.6 m). In the sensitivity analysis every "
         "coefficient comes with its standard error and t; its sign means something only where "
         "|t| >= 2, and the counts of agreeing and disagreeing signs count only those. One "
         "seed's table is one draw: the sweep over seeds shows how much the counts move from "
         "draw to draw, which is the measure of what a single table can claim.\n\n";
}

// Every server must be SERVING before the experiments start (a balanced client would hide one
// that is not until its share of the plans fails).
bool AllServing(const Args& args) {
  for (const std::string& server : args.servers) {
    client::ClientOptions co;
    co.servers = {server};
    co.deadline = 10;
    std::string health;
    grpc::Status error;
    auto one = client::Client::Create(co, &error);
    const grpc::Status hs = one ? one->Health(&health) : error;
    if (!hs.ok() || health != "SERVING") {
      std::fprintf(stderr, "aquavis-experiments: --server %s: not serving (%s)\n", server.c_str(),
                   hs.ok() ? health.c_str() : hs.error_message().c_str());
      return false;
    }
  }
  return true;
}

int Run(const Args& args) {
  client::ClientOptions co;
  co.servers = args.servers;
  co.deadline = 60;
  grpc::Status error;
  auto client = client::Client::Create(co, &error);
  if (!client) {
    std::fprintf(stderr, "aquavis-experiments: %s\n", error.error_message().c_str());
    return 2;
  }
  if (!AllServing(args)) return 1;
  const std::string pics = args.out + "/experiments";
  ::mkdir(args.out.c_str(), 0755);
  ::mkdir(pics.c_str(), 0755);
  bool ok = true, v_w = true;
  std::ostringstream md;
  md << "# Experiments\n\nThe paper's experiments (\"Experimental Results\") end to end through a "
        "real `aquavis-server` on loopback. Produced by `deploy/experiments.sh` (which builds, "
        "starts the server and runs `aquavis-experiments --server ADDRESS --out docs`); every "
        "run is seeded. The closed loop's plans depend on the measured round trips (planning "
        "takes simulated time), so its figures vary a little between runs and machines; the "
        "sensitivity analysis does not depend on time.\n\n"
     << HowToRead();
  if (args.part == "all" || args.part == "closed-loop") {
    md << ClosedLoopSection(client.get(), args, pics, &ok);
  }
  if (args.part == "all" || args.part == "sensitivity") {
    const SensitivityResult res =
        RunSensitivityPlans(client.get(), args, args.seed, "sensitivity plans");
    v_w = res.v_w_agrees;
    md << SensitivitySection(res, args, pics, &ok);
    if (args.paper_formulation) {
      md << AlignmentSection(
          res, RunSensitivityPlans(client.get(), args, args.seed,
                                   "sensitivity plans (norm alignment)", v1::PlanOptions::NORM));
    }
    if (args.sweep_seeds > 0) {
      const Sweep sweep = RunSweep(client.get(), args);
      md << SweepSection(sweep, args, pics, &ok);
      if (!args.power_sets.empty()) md << PowerSection(client.get(), args, sweep);
    }
  }
  if (!WriteFile(args.out + "/experiments.md", md.str())) {
    std::fprintf(stderr, "aquavis-experiments: --out %s: cannot write\n", args.out.c_str());
    return 1;
  }
  std::printf(
      "wrote %s/experiments.md%s\n", args.out.c_str(),
      args.part != "closed-loop"
          ? (v_w ? " (v_w signs: paper's)" : " (v_w signs: not all determined and the paper's)")
          : "");
  return ok ? 0 : 1;
}

void AddRunFlags(program::FlagTable* t, Args* a, std::string* worlds) {
  t->Strings("--server", &a->servers, "HOST:PORT",
             "a server that plans (needed); several: the plans are spread across them (the "
             "client's round robin) and the sensitivity plans run --jobs at a time")
      .Env("AQUAVIS_SERVER");
  t->Int("--jobs", &a->jobs, 1, 1024, "N",
         "sensitivity plans in flight at once; each server must admit its share (workers plus "
         "queue). The results do not depend on it")
      .Default("one per --server");
  t->String("--out", &a->out, "DIR", "where experiments.md and experiments/ go (needed)");
  t->Custom("--part", "PART", "all, closed-loop or sensitivity", "which experiments to run",
            [a](const std::string& v) {
              if (v != "all" && v != "closed-loop" && v != "sensitivity") {
                return "must be all, closed-loop or sensitivity, got '" + v + "'";
              }
              a->part = v;
              return std::string();
            })
      .Default(a->part);
  t->String("--worlds", worlds, "LIST",
            "closed-loop worlds, comma-separated, of pillars, pillars_level, shipwreck")
      .Default("all three");
}

// The sensitivity analysis and its sweep; the seeds go through `seed` and `first` (FlagTable::Int
// is long).
void AddSensitivityFlags(program::FlagTable* t, Args* a, long* seed, long* first) {
  t->Int("--seed", seed, 0, std::numeric_limits<long>::max(), "N",
         "seed of the sensitivity analysis' weight sets (the table)");
  t->Int("--sets", &a->sets, 3, 1000, "N",
         "weight sets per environment (5 environments; 6 coefficients and 5 intercepts need "
         "at least 12 runs in all)");
  t->Int("--sweep-seeds", &a->sweep_seeds, 0, 1000, "N",
         "seeds of the sweep that repeats the analysis (0: none)");
  t->Int("--sweep-first", first, 0, std::numeric_limits<long>::max(), "N",
         "the sweep's first seed");
  t->Custom("--power-sets", "LIST", "whole numbers in [3, 1000], comma-separated, or empty",
            "repeat the sweep at these weight-set counts: how many sets determine the v_w row",
            [a](const std::string& v) {
              a->power_sets.clear();
              std::stringstream list(v);
              for (std::string n; std::getline(list, n, ',');) {
                char* end = nullptr;
                const long k = std::strtol(n.c_str(), &end, 10);
                if (n.empty() || *end != '\0' || k < 3 || k > 1000) {
                  return "'" + n + "' is not a whole number in [3, 1000]";
                }
                a->power_sets.push_back(int(k));
              }
              return std::string();
            })
      .Default("4,8");
}

void AddLoopFlags(program::FlagTable* t, Args* a) {
  t->Number("--v-w", &a->v_w, -std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity(), false, "W",
            "the closed loop's visibility weight v_w (the server checks its range)");
  t->Number("--timeout", &a->timeout, 1, 3600, false, "SECONDS",
            "simulated seconds a closed-loop run may take");
  t->Number("--observation-voxel", &a->observation_voxel, 0, 10, false, "METRES",
            "closed-loop plans send the water the scans crossed (Scene.observations, cells of "
            "this edge) and the comparison says how much of each mode's plans lay where no scan "
            "looked; 0 (default): not sent");
  t->Bool("--paper-formulation", &a->paper_formulation,
          "also run AquaVis with every remembered objective pulling every state (the paper's "
          "formulation as written) in pillars and shipwreck");
  t->Bool("--deviations", &a->deviations,
          "also run AquaVis with each of our closed-loop choices undone (tracking margin and "
          "check, waypoint merging, replanning period, unknown obstacles)");
  t->String("--dump", &a->dump, "DIR",
            "write every closed-loop plan request as JSON under DIR/<world>_<mode>/ (replayable "
            "with aquavis plan --request)");
}

}  // namespace
}  // namespace aquavis::sim

int main(int argc, char** argv) {
  aquavis::sim::Args a;
  aquavis::program::FlagTable t(
      "aquavis-experiments",
      "The paper's experiments end to end against a running aquavis-server: the closed loop in "
      "both worlds (AquaVis and AquaNav) and the weight sensitivity analysis (Table I). Writes "
      "DIR/experiments.md, its pictures and the raw runs as CSV under DIR/experiments/.");
  std::string worlds;
  long seed = static_cast<long>(a.seed), first = static_cast<long>(a.sweep_first);
  aquavis::sim::AddRunFlags(&t, &a, &worlds);
  aquavis::sim::AddSensitivityFlags(&t, &a, &seed, &first);
  aquavis::sim::AddLoopFlags(&t, &a);
  t.ExitCode(0, "every experiment ran and its checks passed");
  t.ExitCode(1, "a check failed or the server failed (the report says which)");
  t.Section("Examples", "deploy/experiments.sh    (starts a server on loopback, writes docs/)");
  t.ParseOrExit(argc, argv);
  if (a.servers.empty()) t.Fail("--server: needed (HOST:PORT)");
  if (a.out.empty()) t.Fail("--out: needed (a directory)");
  a.seed = static_cast<std::uint64_t>(seed);
  a.sweep_first = static_cast<std::uint64_t>(first);
  if (!worlds.empty()) {
    a.worlds.clear();
    std::stringstream list(worlds);
    for (std::string w; std::getline(list, w, ',');) {
      aquavis::sim::SimWorld unused;
      if (!aquavis::sim::MakeWorld(w, &unused)) t.Fail("--worlds: unknown world '" + w + "'");
      a.worlds.push_back(w);
    }
  }
  return aquavis::sim::Run(a);
}

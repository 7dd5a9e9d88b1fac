// The closed-loop half of experiments.md (report.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "figures.h"
#include "report.h"
#include "statistics.h"
#include "writers.h"

namespace aquavis::sim::experiments {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

const ClosedLoopOptions& SetupOf(const std::vector<LoopRun>& runs,
                                 const ClosedLoopOptions& fallback) {
  return runs.empty() ? fallback : runs.front().options;
}

// The sensing and mapping sentences of the introduction.
void SensingProse(const ClosedLoopOptions& o, std::ostream& md) {
  const LidarOptions& l = o.lidar;
  md << "The simulated Aqua2 (" << Fixed(o.vehicle.speed, 1) << " m/s; turn and roll rates at most "
     << Fixed(o.vehicle.max_turn_rate, 1) << " and " << Fixed(o.vehicle.max_roll_rate, 1)
     << " rad/s) drives each world's legs in turn. Every " << Fixed(o.scan_period, 1)
     << " s the lidar (" << Fixed(l.hfov * kDeg, 0) << " x " << Fixed(l.vfov * kDeg, 0)
     << " degrees, tilted down " << Fixed(TiltDownDeg(l), 0) << " degrees, " << l.horizontal_rays
     << " x " << l.vertical_rays << " rays, " << Fixed(l.range, 0) << " m) scans. "
     << (o.known_obstacles
             ? "The planner is given the world's prior map as its obstacles. "
             : "The planner never sees the world: every surface hit enters the vehicle's obstacle "
               "map (")
     << (o.known_obstacles ? ""
                           : Fixed(o.obstacle_voxel) + " m voxels, at most " +
                                 std::to_string(o.max_obstacle_points) +
                                 " points, the oldest dropped first), sent as the "
                                 "request's obstacle cloud; ")
     << "hits on feature-rich surfaces enter the feature map (" << Fixed(o.map_voxel)
     << " m, at most " << o.max_map_points << " points), sent as its feature cloud. ";
}

// The replanning sentences, with the period's claims checked against the measured round trips.
void ReplanningProse(const std::vector<LoopRun>& runs, const ClosedLoopOptions& o,
                     std::ostream& md) {
  const LoopExtraction& e = o.extraction;
  md << "Every " << Fixed(o.replan_period, 1)
     << " s a replan goes to the server through a `ReplanningSession` (DBSCAN " << Fixed(e.eps)
     << " m / " << e.min_points << " points, " << e.memory_capacity << " objectives, "
     << Fixed(e.merge_radius) << " m merge; the memory travels in the messages). Planning takes "
     << "time: the plan starts from the pose the vehicle is predicted to have when the answer "
        "arrives (the previous round trip ahead), the vehicle keeps following its current plan "
        "during the call, and the answer is adopted after the call's measured round trip in "
        "simulated time. A plan is followed only if the server reports it safe and the "
        "follower's predicted path for it keeps d_safe against what the vehicle has sensed. The "
        "replanning period, "
     << Fixed(o.replan_period, 1) << " s, is ours: the paper gives none. ";
  double longest = 0;
  std::size_t replans = 0;
  for (const LoopRun& r : runs) {
    for (const ReplanRecord& p : r.result.replans) longest = std::max(longest, p.latency);
    replans += r.result.replans.size();
  }
  if (replans > 0 && longest < o.replan_period) {
    md << "It is longer than every measured round trip (the longest of " << replans << ", "
       << Fixed(longest, 3) << " s), so a plan always arrived before the next was asked for. ";
  } else if (replans > 0) {
    md << "The longest of the " << replans << " measured round trips, " << Fixed(longest, 3)
       << " s, is not shorter: a plan could arrive after the next was asked for. ";
  }
  md << "Between two replans the vehicle travels at most "
     << Fixed(o.vehicle.speed * o.replan_period, 1) << " m.\n\n";
}

// The table's row for one run.
void LoopRow(const LoopRun& r, std::ostream& md) {
  const ClosedLoopResult& c = r.result;
  const ReplanSummary s = SummarizeReplans(c);
  md << "| " << r.world << " | " << r.mode << " | " << (c.reached ? "yes" : "**no**") << " | "
     << Fixed(c.time, 1) << " | " << Fixed(c.travelled) << " | " << c.replans.size() << " | "
     << c.failed_replans << " (" << c.refused_tracking << ") | " << Fixed(c.feature_m) << " / "
     << Fixed(PassM(c, false)) << " | " << Fixed(c.driven.m()) << " / " << Fixed(PassM(c, true))
     << " | " << Fixed(c.driven.min_segment_clearance(), 3) << " | "
     << Fixed(s.min_planned_clearance, 3) << " | " << Fixed(MaxRollDeg(c), 0) << " | "
     << Fixed(s.latency_median, 3) << " / " << Fixed(s.latency_max, 3) << " | "
     << Fixed(s.start_error_max, 3) << " | "
     << (c.replans.empty() ? 0 : c.replans.back().obstacle_points) << " |\n";
}

// One table row per run; a run that ended in an error is printed to stderr and fails the command.
void LoopTable(const std::vector<LoopRun>& runs, bool all_objectives, std::ostream& md, bool* ok) {
  md << "| world | mode | reached | time s | travelled m | replans | not followed (for the "
        "predicted path) | feature M all / pass | driven M all / pass | driven clearance m | min "
        "planned clearance m | max roll deg | latency median / max s | max start error m | "
        "obstacle points (last) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const LoopRun& r : runs) {
    if (r.all_objectives != all_objectives) continue;
    LoopRow(r, md);
    if (!r.result.error.empty()) {
      std::fprintf(stderr, "aquavis-experiments: %s %s: %s\n", r.world.c_str(), r.mode.c_str(),
                   r.result.error.c_str());
      *ok = false;
    }
  }
  md << "\n";
}

std::string ShareText(const MeanSe& m) {
  return Fixed(m.mean, 3) + " +- " + Fixed(m.se, 3) + " (" + std::to_string(m.n) + " plans)";
}

// One line per world: AquaVis against AquaNav (the default formulation).
void LoopComparison(const std::vector<LoopRun>& runs, std::ostream& md) {
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
    const LoopRun &nav = runs[i], &vis = runs[i + 1];
    if (nav.all_objectives || vis.all_objectives || nav.world != vis.world) continue;
    md << "- **" << nav.world << "**: feature M (pass) " << Fixed(PassM(vis.result, false))
       << " (AquaVis) versus " << Fixed(PassM(nav.result, false)) << " (AquaNav); driven M "
       << Fixed(vis.result.driven.m()) << " versus " << Fixed(nav.result.driven.m())
       << "; driven clearance " << Fixed(vis.result.driven.min_segment_clearance(), 3) << " / "
       << Fixed(nav.result.driven.min_segment_clearance(), 3) << " m (d_safe "
       << Fixed(vis.options.clearance) << " m); AquaVis rolls up to "
       << Fixed(MaxRollDeg(vis.result), 0) << " degrees, AquaNav "
       << Fixed(MaxRollDeg(nav.result), 0) << ".";
    const MeanSe a = UnknownShare(vis.result), b = UnknownShare(nav.result);
    if (a.n > 0 && b.n > 0) {
      md << " Share of the followed plans' swept volume where no scan had looked: " << ShareText(a)
         << " (AquaVis) versus " << ShareText(b) << " (AquaNav).";
    }
    md << "\n";
  }
  md << "\n";
}

// The paper's formulation as written, and, only when some of its runs missed their goal, why.
void PaperFormulation(const std::vector<LoopRun>& runs, std::ostream& md, bool* ok) {
  int count = 0, missed = 0;
  for (const LoopRun& r : runs) {
    if (!r.all_objectives) continue;
    ++count;
    missed += !r.result.reached;
  }
  if (count == 0) return;
  md << "### The paper's formulation as written\n\nAquaVis with every remembered objective "
        "pulling every state (no `objectives_ahead_only`), beside the default above:\n\n";
  LoopTable(runs, true, md, ok);
  md << missed << " of these " << count << " runs did not reach the goal in the "
     << Fixed(runs.front().options.timeout, 0) << " s given.";
  if (missed > 0) {
    md << " A run that does not reach its goal lingers by objectives it has passed (its replans "
          "above): the visibility cost of the greedy formulation outweighs the metres back, so "
          "each new plan turns towards the objective just behind. This is why the default plans "
          "only for objectives ahead (`PlanOptions.objectives_ahead_only`).";
  }
  md << "\n\n";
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
void LoopPictures(const std::vector<LoopRun>& runs, const std::vector<std::string>& worlds,
                  const std::string& pics, std::ostream& md, bool* ok) {
  for (const std::string& world : worlds) {
    SimWorld w;
    MakeWorld(world, &w);
    std::vector<NamedRun> named;
    int min_features = ClosedLoopOptions().min_features;
    for (const LoopRun& r : runs) {
      if (r.world != world || r.all_objectives) continue;
      named.push_back({r.mode, &r.result});
      min_features = r.options.min_features;
    }
    const std::string top = world + "_top.svg", feat = world + "_features.svg";
    const std::string dir = pics + "/";
    if (!WriteFile(dir + top, TopViewSvg(w, named, min_features)) ||
        !WriteFile(dir + feat, FeaturesOverTimeSvg(w, named))) {
      *ok = false;
    }
    md << "### " << world << "\n\n"
       << w.description << ". Top view (obstacles red, feature "
       << "regions blue, a dot per scan, filled when the scan observed at least " << min_features
       << " features):\n\n![" << world << " top view](experiments/" << top
       << ")\n\nFeatures observed per scan over time (the paper's Figure 7"
       << (world == "shipwreck" ? "f" : "c") << "):\n\n![" << world << " features](experiments/"
       << feat << ")\n\n";
    for (const LoopRun& r : runs) {
      if (r.world == world) ReplanDetails(r, md);
    }
  }
}

// Our choices, each undone: one row per variant run, and what the rows say, computed.
std::string VariantTable(const std::vector<VariantRun>& variants, bool* ok) {
  if (variants.empty()) return "";
  const double d_safe = variants.front().options.clearance;
  std::ostringstream md;
  md << "### Our choices, each undone\n\nAquaVis in each world with one of our choices taken "
        "back (the driven clearance must stay at least d_safe = "
     << Fixed(d_safe) << " m; the planned one is what the plans were asked to keep):\n\n"
     << "| world | variant | reached | time s | driven clearance m | not followed (for the "
        "predicted path) | feature M pass | driven M |\n|---|---|---|---|---|---|---|---|\n";
  int below = 0;
  for (const VariantRun& v : variants) {
    const ClosedLoopResult& c = v.result;
    if (!c.error.empty()) *ok = false;
    const double clearance = c.driven.min_segment_clearance();
    const bool under = !(clearance >= v.options.clearance);
    below += under;
    md << "| " << v.world << " | " << v.variant << " | " << (c.reached ? "yes" : "**no**") << " | "
       << Fixed(c.time, 1) << " | "
       << (under ? "**" + Fixed(clearance, 3) + "**" : Fixed(clearance, 3)) << " | "
       << c.failed_replans << " (" << c.refused_tracking << ") | " << Fixed(PassM(c, false))
       << " | " << Fixed(c.driven.m()) << " |\n";
  }
  md << "\n"
     << (below > 0 ? std::to_string(below) + " of " + std::to_string(variants.size()) +
                         " driven clearances, in bold, are below d_safe: the choice each undoes "
                         "is what kept the vehicle clear there.\n\n"
                   : "None of these " + std::to_string(variants.size()) +
                         " runs comes below d_safe: in the default formulation the choices are "
                         "margins here, not what keeps the vehicle clear. They were made for the "
                         "plans that pull the vehicle back and forth (the paper's formulation "
                         "above; `TrackingSafetyTest`).\n\n");
  return md.str();
}

}  // namespace

std::string LoopIntroduction(const std::vector<LoopRun>& runs, const ClosedLoopOptions& fallback) {
  const ClosedLoopOptions& o = SetupOf(runs, fallback);
  std::ostringstream md;
  md << "## Closed loop in unknown environments: AquaNav versus AquaVis\n\n";
  SensingProse(o, md);
  ReplanningProse(runs, o, md);
  md << "*Feature M*: the fraction of scans that return at least " << o.min_features
     << " feature points (a trackable cluster); *pass*: only the scans of the pass leg (the "
        "paper counts Shipwreck \"excluding ascent and descent\"). *Driven M*: the server's "
        "evaluator on the driven path (one state per scan) against the feature regions' true "
        "surface points, each region seen when a camera sees one of them with its sight line "
        "free (visibility.h), the paper's M. *Driven clearance*: the evaluator's continuous "
        "swept-hull clearance of the driven path against the true solids. *Latency*: the "
        "simulated seconds from a replan's request to its adoption (the measured round trip); "
        "*start error*: how far the vehicle was from the predicted start when the answer "
        "came.\n\n";
  return md.str();
}

std::string LoopDeviations(const std::vector<LoopRun>& runs, const ClosedLoopOptions& base) {
  const ClosedLoopOptions& o = SetupOf(runs, base);
  int paper = 0, reached = 0;
  for (const LoopRun& r : runs) {
    if (!r.all_objectives) continue;
    ++paper;
    reached += r.result.reached;
  }
  std::ostringstream md;
  md << "Where this differs from the paper's setup; measured where the rows above measure it:\n\n"
     << "- Plans use `objectives_ahead_only`.";
  if (paper > 0) {
    md << " Measured: with the paper's formulation as written (the table above) " << reached
       << " of " << paper << " runs reached the goal in the time given.";
  }
  md << "\n";
  SimWorld pillars, wreck;
  const PassGeometry p = MakeWorld("pillars", &pillars) ? DescribePass(pillars) : PassGeometry{};
  const PassGeometry s = MakeWorld("shipwreck", &wreck) ? DescribePass(wreck) : PassGeometry{};
  if (p.found) {
    md << "- The paper does not give its features' heights. Pillars' feature regions lie "
       << Fixed(p.features_min, 1) << " to " << Fixed(p.features_max, 1)
       << " m above the path. `pillars_level` puts them at path height (its rows above).\n";
  }
  if (s.found) {
    md << "- The Shipwreck's feature regions lie " << Fixed(s.features_min, 1) << " to "
       << Fixed(s.features_max, 1) << " m above the pass; the legs (descent from "
       << Fixed(s.start_above, 1)
       << " m above the pass, ascent after it) are ours, the paper "
          "shows them only in its figure. Feature M is given over the whole run and over the "
          "pass alone, the paper's \"excluding ascent and descent\".\n";
  }
  md << "- The alignment term is squared; the paper's Eq. spec_align (7) is the unsquared norm, "
        "available as `PlanOptions.alignment = NORM`, measured on Table I in the sensitivity "
        "section below; the closed loop uses the squared term.\n"
     << "- Plans keep d_safe plus a " << Fixed(o.tracking_margin) << " m tracking margin ("
     << Fixed(o.clearance + o.tracking_margin) << " m), and a plan whose predicted path comes "
     << "closer than d_safe is not followed: the driven path is what must keep "
     << Fixed(o.clearance) << " m. Waypoints closer than " << Fixed(o.waypoint_spacing)
     << " m along a plan are merged before the vehicle gets them. The replanning period ("
     << Fixed(o.replan_period, 1)
     << " s) is ours. Each is undone in the table \"Our choices, "
        "each undone\" when that part runs.\n"
     << "- Not measured: the obstacle map comes from the same simulated lidar as the features "
        "(the paper's AquaNav maps from SVIn2's point cloud); odometry is exact.\n\n";
  return md.str();
}

std::string ClosedLoopSection(const std::vector<LoopRun>& runs,
                              const std::vector<VariantRun>& variants, const Args& args,
                              const std::string& pics, bool* ok) {
  const ClosedLoopOptions base = LoopSettings(args);
  std::ostringstream md;
  md << LoopIntroduction(runs, base);
  LoopTable(runs, false, md, ok);
  LoopComparison(runs, md);
  PaperFormulation(runs, md, ok);
  md << LoopDeviations(runs, base) << VariantTable(variants, ok);
  LoopPictures(runs, args.worlds, pics, md, ok);
  return md.str();
}

std::string Preamble(const ClosedLoopOptions& base) {
  return "# Experiments\n\nThe paper's experiments (\"Experimental Results\") end to end "
         "through a real `aquavis-server` on loopback. Produced by `deploy/experiments.sh` (which "
         "builds, starts the server and runs `aquavis-experiments --server ADDRESS --out docs`); "
         "every run is seeded. The closed loop's plans depend on the measured round trips "
         "(planning takes simulated time), so its figures vary a little between runs and "
         "machines; the sensitivity analysis does not depend on time.\n\n"
         "**How to read these numbers.** The closed-loop rows are single runs: one world, one "
         "mode, deterministic but for the planning latency, so a difference of a few hundredths "
         "in M between AquaVis and AquaNav is one run's, not a population's; the per-scan "
         "figures and the replans under each world show where it comes from. A driven "
         "clearance is the minimum over the whole driven path against the true solids: the "
         "guarantee is that it is at least d_safe (" +
         Fixed(base.clearance) +
         " m). In the sensitivity analysis every coefficient comes with its standard error and "
         "t; its sign means something only where |t| >= 2, and the counts of agreeing and "
         "disagreeing signs count only those. One seed's table is one draw: the sweep over seeds "
         "shows how much the counts move from draw to draw, which is the measure of what a "
         "single table can claim.\n\n";
}

}  // namespace aquavis::sim::experiments

// aquavis-experiments: the paper's experiments end to end against a running aquavis-server. Its
// flags: the table in main() (`aquavis-experiments --help`). deploy/experiments.sh starts a server
// on loopback and runs this with --out docs.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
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
  int sets = 10;
  double v_w = ClosedLoopOptions().v_w;
  bool all_objectives = false;  // --all-objectives: the paper's formulation, no ahead-only filter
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
  ClosedLoopResult result;
};

// The four runs: both worlds, AquaNav then AquaVis in each.
std::vector<LoopRun> RunLoops(client::Client* client, const Args& args) {
  std::vector<LoopRun> runs;
  ProgressBar bar("closed-loop runs", 4);
  for (const std::string world : {"pillars", "shipwreck"}) {
    SimWorld w;
    MakeWorld(world, &w);
    for (const bool aquanav : {true, false}) {
      ClosedLoopOptions o;
      o.aquanav = aquanav;
      o.v_w = args.v_w;
      o.objectives_ahead_only = !args.all_objectives;
      if (!args.dump.empty()) {
        o.dump_dir = args.dump + "/" + world + (aquanav ? "_aquanav" : "_aquavis");
        ::mkdir(args.dump.c_str(), 0755);
        ::mkdir(o.dump_dir.c_str(), 0755);
      }
      runs.push_back({world, aquanav ? "AquaNav" : "AquaVis", RunClosedLoop(client, w, o)});
      bar.Tick(world + (aquanav ? " AquaNav" : " AquaVis"));
    }
  }
  return runs;
}

void LoopIntroduction(std::ostream& md) {
  md << "## Closed loop: Pillars and Shipwreck, AquaNav versus AquaVis\n\n"
     << "The simulated Aqua2 (0.4 m/s, bounded turn and roll rates) starts at (0, 0, 0) facing "
        "the goal (12, 0, 0). Every 0.5 s the lidar (120 x 90 degrees, tilted down 40 degrees, "
        "100 x 75 rays, 6 m) scans; hits on feature-rich surfaces enter a voxel map (0.05 m, at "
        "most 60000 points). Every 2 s the map goes to the server through a `ReplanningSession` "
        "(DBSCAN 0.2 m / 5 points, 15 objectives, 0.5 m merge; the memory travels in the "
        "messages), and the vehicle follows the new plan if the server reports it safe. "
        "Obstacles are known to the planner (the prior map); features only as sensed.\n\n"
        "*Feature M*: the fraction of scans that return at least 5 feature points (a trackable "
        "cluster). *Driven M*: the server's evaluator on the driven path (one state per scan) "
        "against the true centres of the feature regions, the paper's M. *Driven clearance*: the "
        "evaluator's continuous swept-hull clearance of the driven path.\n\n";
}

// One table row per run; a run that ended in an error is printed to stderr and fails the command.
void LoopTable(const std::vector<LoopRun>& runs, std::ostream& md, bool* ok) {
  md << "| world | mode | reached | time s | travelled m | replans | not followed (for the "
        "predicted path) | feature M "
        "| driven M | driven clearance m | min planned clearance m | max roll deg | replan round "
        "trip median / max ms |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const LoopRun& r : runs) {
    const ClosedLoopResult& c = r.result;
    std::vector<double> rt;
    double min_planned = std::numeric_limits<double>::infinity();
    for (const ReplanRecord& p : c.replans) {
      rt.push_back(1e3 * p.round_trip);
      if (p.followed) min_planned = std::min(min_planned, p.plan_clearance);
    }
    md << "| " << r.world << " | " << r.mode << " | " << (c.reached ? "yes" : "**no**") << " | "
       << Fixed(c.time, 1) << " | " << Fixed(c.travelled) << " | " << c.replans.size() << " | "
       << c.failed_replans << " (" << c.refused_tracking << ") | " << Fixed(c.feature_m) << " | "
       << Fixed(c.driven.m()) << " | " << Fixed(c.driven.min_segment_clearance(), 3) << " | "
       << Fixed(min_planned, 3) << " | " << Fixed(MaxRollDeg(c), 0) << " | " << Fixed(Median(rt), 1)
       << " / " << Fixed(rt.empty() ? 0 : *std::max_element(rt.begin(), rt.end()), 1) << " |\n";
    if (!c.error.empty()) {
      std::fprintf(stderr, "aquavis-experiments: %s %s: %s\n", r.world.c_str(), r.mode.c_str(),
                   c.error.c_str());
      *ok = false;
    }
  }
  md << "\n";
}

// One line per world: AquaVis against AquaNav.
void LoopComparison(const std::vector<LoopRun>& runs, std::ostream& md) {
  const double clearance = 0.6;
  for (std::size_t i = 0; i + 1 < runs.size(); i += 2) {
    const LoopRun &nav = runs[i], &vis = runs[i + 1];
    md << "- **" << nav.world << "**: feature M " << Fixed(vis.result.feature_m) << " (AquaVis) "
       << "versus " << Fixed(nav.result.feature_m) << " (AquaNav); driven M "
       << Fixed(vis.result.driven.m()) << " versus " << Fixed(nav.result.driven.m())
       << "; driven clearance " << Fixed(vis.result.driven.min_segment_clearance(), 3) << " / "
       << Fixed(nav.result.driven.min_segment_clearance(), 3) << " m (requested " << clearance
       << " m); AquaVis rolls up to " << Fixed(MaxRollDeg(vis.result), 0)
       << " degrees to bring the features into the down-tilted camera's view (the paper's "
          "90-degree roll), AquaNav "
       << Fixed(MaxRollDeg(nav.result), 0) << ".\n";
  }
}

void LoopDeviations(const Args& args, std::ostream& md) {
  md << "\nWhere this differs from the paper's setup, and why:\n\n";
  if (args.all_objectives) {
    md << "- These runs use the paper's formulation as written (`--all-objectives`: every "
          "remembered objective pulls every state, no `objectives_ahead_only`). A run that does "
          "not reach its goal lingers by objectives already passed: the greedy visibility cost "
          "outweighs the few metres back.\n";
  } else {
    md << "- Plans use `objectives_ahead_only`. With the paper's formulation alone (every "
          "remembered objective pulls every state), the replanning vehicle lingered at the last "
          "pillar until the 120 s timeout: the greedy visibility cost outweighs the few metres "
          "back, so each new plan turned towards the objective just passed "
          "(`aquavis-experiments --all-objectives` reproduces it).\n";
  }
  md << "- Plans keep d_safe plus a 0.15 m tracking margin (0.75 m): the vehicle cuts corners and "
        "lags a new plan by its turn rate, and the driven path is what must keep 0.6 m.\n"
        "- Waypoints closer than 0.3 m along a plan are merged before the vehicle gets them: the "
        "optimizer bunches states where it lingers in view of an objective, and a follower "
        "circles bunched waypoints.\n"
        "- The Shipwreck world's side features sit on the upper strip of the hull (0.1 to 0.6 m "
        "above the path): with features lower on the side the straight AquaNav pass sees them too "
        "and the comparison says little (the built-in planner scene keeps them there).\n"
        "- Planning takes no simulated time; obstacles come from a prior map, features only from "
        "the lidar.\n\n";
}

// The replans of one run, folded.
void ReplanDetails(const LoopRun& r, std::ostream& md) {
  md << "<details><summary>" << r.mode
     << " replans</summary>\n\n| t s | code | outcome | "
        "followed | objectives | map points | plan M | round trip ms | server ms |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const ReplanRecord& p : r.result.replans) {
    md << "| " << Fixed(p.time, 1) << " | " << p.code << " | " << p.outcome << " | "
       << (p.followed ? "yes" : "no") << " | " << p.objectives << " | " << p.map_points << " | "
       << Fixed(p.plan_m) << " | " << Fixed(1e3 * p.round_trip, 1) << " | "
       << Fixed(1e3 * p.server_total, 1) << " |\n";
  }
  md << "\n</details>\n\n";
}

// Per world: the top view and the features-over-time figure, then each run's replans.
void LoopPictures(const std::vector<LoopRun>& runs, const std::string& pics, std::ostream& md,
                  bool* ok) {
  for (const std::string world : {"pillars", "shipwreck"}) {
    SimWorld w;
    MakeWorld(world, &w);
    std::vector<NamedRun> named;
    for (const LoopRun& r : runs) {
      if (r.world == world) named.push_back({r.mode, &r.result});
    }
    const std::string top = world + "_top.svg", feat = world + "_features.svg";
    const std::string dir = pics + "/";
    if (!WriteFile(dir + top, TopViewSvg(w, named, 5)) ||
        !WriteFile(dir + feat, FeaturesOverTimeSvg(named))) {
      *ok = false;
    }
    md << "### " << world << "\n\nTop view (obstacles red, feature regions blue, a dot per scan, "
       << "filled when the scan observed features):\n\n![" << world << " top view](experiments/"
       << top << ")\n\nFeatures observed per scan over time (the paper's Figure 7"
       << (world == "pillars" ? "c" : "f") << "):\n\n![" << world << " features](experiments/"
       << feat << ")\n\n";
    for (const LoopRun& r : runs) {
      if (r.world == world) ReplanDetails(r, md);
    }
  }
}

std::string ClosedLoopSection(client::Client* client, const Args& args, const std::string& pics,
                              bool* ok) {
  const std::vector<LoopRun> runs = RunLoops(client, args);
  std::ostringstream md;
  LoopIntroduction(md);
  LoopTable(runs, md, ok);
  LoopComparison(runs, md);
  LoopDeviations(args, md);
  LoopPictures(runs, pics, md, ok);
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
       "r_w weighs rotation changes; the paper's coefficients for it are the smallest in every "
       "row (|q| <= 0.32), i.e. barely distinguishable from zero there as well."},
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

SensitivityResult RunSensitivityPlans(client::Client* client, const Args& args) {
  ProgressBar bar("sensitivity plans", int(SensitivityEnvironments().size()) * args.sets);
  SensitivityResult res = RunSensitivity(
      client, args.seed, args.sets, [&](const std::string& env) { bar.Tick(env); },
      args.jobs > 0 ? args.jobs : int(args.servers.size()));
  for (const SensitivityRun& r : res.runs) {
    if (r.code != "OK") {
      std::fprintf(stderr, "aquavis-experiments: %s set %d: %s %s\n", r.env.c_str(), r.set,
                   r.code.c_str(), r.message.c_str());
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
  md << "## Sensitivity analysis (Table I)\n\n"
     << "Five environments (`blocks`: objectives 3 m to the left of the line with two boxes by "
        "it; `open`: the same objectives, no obstacles; `pillars`; `shipwreck`; `clutter`, seed "
        "3), each from the 12 m straight line only (no detours, no sampling), the penalty "
        "collision form so that o_w acts, objectives extracted by the server from each scene's "
        "feature cloud. "
     << args.sets << " weight sets (seed " << args.seed
     << "): the service defaults (t_w r_w o_w d_w a_w v_w = 1 1 20 1 1 1), then the defaults "
        "times 10^u, u uniform in [-1, 1] per weight. "
     << res.used << " of " << res.runs.size()
     << " plans came back safe and enter the pooled least-squares fit K = Q^T W + b, W = "
        "log10 of the weights. Raw runs: [sensitivity_runs.csv](experiments/"
        "sensitivity_runs.csv).\n\n";
}

// Table I's rows, ours under the paper's, with the sign comparison; each disagreement goes to
// *notes with its statistics and explanation. Returns the number of disagreements.
int SensitivityTable(const SensitivityResult& res, std::ostream& md, std::ostream& notes, bool* ok,
                     bool* v_w_signs) {
  int disagreements = 0;
  md << "| K | source | t_w | r_w | o_w | d_w | a_w | v_w | b | R^2 |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  const char* row_names[] = {"Vis. Obj. (d_obj)", "Traj. Len.", "Align Dis. (d_align)"};
  *v_w_signs = true;
  for (int k = 0; k < 3; ++k) {
    const LinearFit& fit = res.fits[k];
    if (!fit.error.empty()) {
      md << "| " << row_names[k] << " | ours | " << fit.error << " |||||||\n";
      *ok = false;
      *v_w_signs = false;
      continue;
    }
    md << "| " << row_names[k] << " | paper |";
    for (int j = 0; j < 7; ++j) md << " " << Fixed(kPaperTable[k][j]) << " |";
    md << " |\n| | ours |";
    for (int j = 0; j < 6; ++j) md << " " << Fixed(fit.q(j)) << " ± " << Fixed(fit.q_se(j)) << " |";
    md << " " << Fixed(fit.b) << " | " << Fixed(fit.r2) << " |\n| | sign agrees |";
    for (int j = 0; j < 6; ++j) {
      const bool agree = (fit.q(j) > 0) == (kPaperTable[k][j] > 0);
      md << " " << (agree ? "yes" : "**no**") << " |";
      if (j == 5 && !agree) *v_w_signs = false;
      if (agree) continue;
      ++disagreements;
      const double t = fit.q(j) / fit.q_se(j);
      notes << "- **" << kWeightNames[j] << " on " << kResponseNames[k] << "**: ours "
            << Fixed(fit.q(j)) << " ± " << Fixed(fit.q_se(j)) << " (t = " << Fixed(t, 1)
            << (std::abs(t) < 2 ? ", within two standard errors of zero" : ", significant")
            << "), paper " << Fixed(kPaperTable[k][j]) << ". " << Explanations().at(kWeightNames[j])
            << "\n";
    }
    md << " |\n";
  }
  return disagreements;
}

std::string SensitivitySection(client::Client* client, const Args& args, const std::string& pics,
                               bool* ok, bool* v_w_signs) {
  const SensitivityResult res = RunSensitivityPlans(client, args);
  if (!WriteRunsCsv(res.runs, pics + "/sensitivity_runs.csv")) *ok = false;
  std::ostringstream md, notes;
  SensitivityIntroduction(args, res, md);
  const int disagreements = SensitivityTable(res, md, notes, ok, v_w_signs);
  md << "\n± is one standard error of the coefficient. The v_w column "
     << (*v_w_signs ? "has the paper's signs in every row"
                    : "does **not** have the paper's signs in every row")
     << " (negative for d_obj, positive for length and d_align).\n\n";
  md << "### Disagreements with Table I (" << disagreements << ")\n\n";
  if (disagreements == 0) {
    md << "None: every coefficient has the paper's sign.\n\n";
  } else {
    md << notes.str() << "\n";
  }
  // Per environment, the default weights, for orientation.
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
  bool ok = true, v_w_signs = true;
  std::ostringstream md;
  md << "# Experiments\n\nThe paper's experiments (\"Experimental Results\") end to end through a "
        "real `aquavis-server` on loopback. Produced by `deploy/experiments.sh` (which builds, "
        "starts the server and runs `aquavis-experiments --server ADDRESS --out docs`); every "
        "run is seeded and repeatable: only the times change between runs.\n\n";
  if (args.part == "all" || args.part == "closed-loop")
    md << ClosedLoopSection(client.get(), args, pics, &ok);
  if (args.part == "all" || args.part == "sensitivity") {
    md << SensitivitySection(client.get(), args, pics, &ok, &v_w_signs);
  }
  if (!WriteFile(args.out + "/experiments.md", md.str())) {
    std::fprintf(stderr, "aquavis-experiments: --out %s: cannot write\n", args.out.c_str());
    return 1;
  }
  std::printf("wrote %s/experiments.md%s\n", args.out.c_str(),
              args.part != "closed-loop"
                  ? (v_w_signs ? " (v_w signs: paper's)" : " (v_w signs: DIFFER from paper)")
                  : "");
  return ok ? 0 : 1;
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
  t.Strings("--server", &a.servers, "HOST:PORT",
            "a server that plans (needed); several: the plans are spread across them (the "
            "client's round robin) and the sensitivity plans run --jobs at a time")
      .Env("AQUAVIS_SERVER");
  t.Int("--jobs", &a.jobs, 1, 1024, "N",
        "sensitivity plans in flight at once; each server must admit its share (workers plus "
        "queue). The results do not depend on it")
      .Default("one per --server");
  t.String("--out", &a.out, "DIR", "where experiments.md and experiments/ go (needed)");
  t.Custom("--part", "PART", "all, closed-loop or sensitivity", "which experiments to run",
           [&a](const std::string& v) {
             if (v != "all" && v != "closed-loop" && v != "sensitivity") {
               return "must be all, closed-loop or sensitivity, got '" + v + "'";
             }
             a.part = v;
             return std::string();
           })
      .Default(a.part);
  long seed = static_cast<long>(a.seed);
  t.Int("--seed", &seed, 0, std::numeric_limits<long>::max(), "N",
        "seed of the sensitivity analysis' weight sets");
  t.Int("--sets", &a.sets, 8, 1000, "N",
        "weight sets of the sensitivity analysis (at least 8: 7 coefficients)");
  t.Number("--v-w", &a.v_w, -std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity(), false, "W",
           "the closed loop's visibility weight v_w (the server checks its range)");
  t.Switch("--all-objectives", &a.all_objectives,
           "plan the closed loop against every remembered objective (the paper's formulation as "
           "written; no objectives_ahead_only)");
  t.String("--dump", &a.dump, "DIR",
           "write every closed-loop plan request as JSON under DIR/<world>_<mode>/ (replayable "
           "with aquavis plan --request)");
  t.ExitCode(0, "every experiment ran and its checks passed");
  t.ExitCode(1, "a check failed or the server failed (the report says which)");
  t.Section("Examples", "deploy/experiments.sh    (starts a server on loopback, writes docs/)");
  t.ParseOrExit(argc, argv);
  if (a.servers.empty()) t.Fail("--server: needed (HOST:PORT)");
  if (a.out.empty()) t.Fail("--out: needed (a directory)");
  a.seed = static_cast<std::uint64_t>(seed);
  return aquavis::sim::Run(a);
}

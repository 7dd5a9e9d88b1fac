#include "runner.h"

#include <sys/stat.h>

#include <cstdio>
#include <functional>
#include <sstream>
#include <tuple>

#include "figures.h"

namespace aquavis::sim::experiments {

ClosedLoopOptions LoopSettings(const Args& args) {
  ClosedLoopOptions o;
  o.v_w = args.v_w;
  o.timeout = args.timeout;
  o.observation_voxel = args.observation_voxel;
  return o;
}

ClosedLoopOptions LoopOptions(const Args& args, const std::string& world, bool aquanav,
                              bool all_objectives) {
  ClosedLoopOptions o = LoopSettings(args);
  o.aquanav = aquanav;
  o.objectives_ahead_only = !all_objectives;
  if (!args.dump.empty()) {
    o.dump_dir = args.dump + "/" + world + (aquanav ? "_aquanav" : "_aquavis") +
                 (all_objectives ? "_all" : "");
    ::mkdir(args.dump.c_str(), 0755);
    ::mkdir(o.dump_dir.c_str(), 0755);
  }
  return o;
}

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
    LoopRun run{
        world, aquanav ? "AquaNav" : "AquaVis", all, LoopOptions(args, world, aquanav, all), {}};
    run.result = RunClosedLoop(client, w, run.options);
    runs.push_back(std::move(run));
    bar.Tick(world + (aquanav ? " AquaNav" : " AquaVis") + (all ? " (all objectives)" : ""));
  }
  return runs;
}

std::vector<VariantRun> RunVariants(client::Client* client, const Args& args) {
  struct Variant {
    std::string name;
    std::function<void(ClosedLoopOptions*)> apply;
  };
  const ClosedLoopOptions base = LoopSettings(args);
  std::ostringstream faster;
  faster << "replanning every " << 0.5 * base.replan_period << " s";
  const std::vector<Variant> variants = {
      {"as above", [](ClosedLoopOptions*) {}},
      {"no tracking margin (plans at d_safe)",
       [](ClosedLoopOptions* o) { o->tracking_margin = 0; }},
      {"no tracking check", [](ClosedLoopOptions* o) { o->check_tracking = false; }},
      {"no waypoint merging", [](ClosedLoopOptions* o) { o->waypoint_spacing = 0; }},
      {faster.str(), [](ClosedLoopOptions* o) { o->replan_period = 0.5 * o->replan_period; }},
      {"obstacles known (the prior map)", [](ClosedLoopOptions* o) { o->known_obstacles = true; }},
  };
  std::vector<std::string> worlds;
  for (const std::string& w : args.worlds) {
    if (w != "pillars_level") worlds.push_back(w);
  }
  std::vector<VariantRun> out;
  ProgressBar bar("closed-loop variants", int(worlds.size() * variants.size()));
  for (const std::string& world : worlds) {
    SimWorld w;
    MakeWorld(world, &w);
    for (const Variant& v : variants) {
      VariantRun run{world, v.name, base, {}};
      v.apply(&run.options);
      run.result = RunClosedLoop(client, w, run.options);
      bar.Tick(world + " " + v.name);
      out.push_back(std::move(run));
    }
  }
  return out;
}

SensitivityResult RunSensitivityPlans(client::Client* client, const Args& args, std::uint64_t seed,
                                      const std::string& label,
                                      v1::PlanOptions::AlignmentForm alignment) {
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

Sweep RunSweep(client::Client* client, const Args& args) {
  Sweep sw;
  sw.sets = args.sets;
  for (int i = 0; i < args.sweep_seeds; ++i) {
    const std::uint64_t seed = args.sweep_first + std::uint64_t(i);
    sw.seeds.push_back(seed);
    sw.results.push_back(
        RunSensitivityPlans(client, args, seed, "sweep seed " + std::to_string(seed)));
  }
  return sw;
}

std::vector<Sweep> RunPowerSweeps(client::Client* client, const Args& args) {
  std::vector<Sweep> out;
  for (int sets : args.power_sets) {
    Args fewer = args;
    fewer.sets = sets;
    out.push_back(RunSweep(client, fewer));
  }
  return out;
}

}  // namespace aquavis::sim::experiments

// Running the experiments against the servers: the closed-loop runs, our choices each undone, the
// sensitivity plans and their sweeps over seeds and set counts. Results only: the report
// (report.h) turns them into prose and tables, the writers (writers.h) into files.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "aquavis/client/client.h"
#include "aquavis/sim/closed_loop.h"
#include "aquavis/sim/sensitivity.h"
#include "args.h"

namespace aquavis::sim::experiments {

/// The closed loop's settings the flags give (v_w, the timeout, the observation voxel) over the
/// defaults: what every run shares. Creates nothing.
ClosedLoopOptions LoopSettings(const Args& args);

/// The closed loop's options of one run: LoopSettings; `aquanav`: plan
/// in AquaNav mode; `all_objectives`: the paper's formulation as written (no
/// objectives_ahead_only). With --dump, the run's requests go under DUMP/<world>_<mode>[_all].
ClosedLoopOptions LoopOptions(const Args& args, const std::string& world, bool aquanav,
                              bool all_objectives);

struct LoopRun {
  std::string world, mode;      ///< mode: "AquaNav" or "AquaVis"
  bool all_objectives = false;  ///< the paper's formulation as written
  ClosedLoopOptions options;    ///< what the run was given
  ClosedLoopResult result;
};

/// Every world, AquaNav then AquaVis; then, with --paper-formulation, AquaVis with every
/// remembered objective in the paper's worlds (all but pillars_level).
std::vector<LoopRun> RunLoops(client::Client* client, const Args& args);

/// AquaVis with one of our closed-loop choices taken back.
struct VariantRun {
  std::string world, variant;  ///< variant: "as above" is the default itself
  ClosedLoopOptions options;
  ClosedLoopResult result;
};

/// Each variant in each of the paper's worlds of args.worlds (all but pillars_level).
std::vector<VariantRun> RunVariants(client::Client* client, const Args& args);

/// The sensitivity analysis at `seed` with args.sets sets per environment, its failed plans
/// reported on stderr.
SensitivityResult RunSensitivityPlans(
    client::Client* client, const Args& args, std::uint64_t seed, const std::string& label,
    v1::PlanOptions::AlignmentForm alignment = v1::PlanOptions::SQUARED);

/// The analysis repeated for args.sweep_seeds seeds from args.sweep_first.
struct Sweep {
  int sets = 0;  ///< weight sets per environment
  std::vector<std::uint64_t> seeds;
  std::vector<SensitivityResult> results;
};
Sweep RunSweep(client::Client* client, const Args& args);

/// The sweep at each of args.power_sets.
std::vector<Sweep> RunPowerSweeps(client::Client* client, const Args& args);

}  // namespace aquavis::sim::experiments

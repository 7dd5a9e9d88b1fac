// aquavis-experiments' settings: what its flags set (main.cc's flag table documents each one).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquavis/sim/closed_loop.h"
#include "aquavis/sim/worlds.h"

namespace aquavis::sim::experiments {

struct Args {
  std::vector<std::string> servers;
  std::string out, part = "all", dump;
  int jobs = 0;  ///< sensitivity plans in flight; 0: one per server
  std::uint64_t seed = 2021;
  int sets = 20;         ///< weight sets per environment
  int sweep_seeds = 20;  ///< seeds of the sweep (0: no sweep)
  std::uint64_t sweep_first = 1;
  double v_w = ClosedLoopOptions().v_w;
  double timeout = ClosedLoopOptions().timeout;
  double observation_voxel = 0;  ///< > 0: closed-loop plans report unknown space
  std::vector<std::string> worlds = WorldNames();
  bool paper_formulation = true;         ///< also run AquaVis with every remembered objective
  bool deviations = true;                ///< measure our choices: AquaVis with each one undone
  std::vector<int> power_sets = {4, 8};  ///< the sweep again at these set counts
};

}  // namespace aquavis::sim::experiments

// aquavis-load's built-in scenarios, each one request built in memory from the simulator's
// Shipwreck world (`--write-request FILE` writes it as protobuf JSON, replayable with --request):
//
//   replan    the closed loop's replanning call as the service's real input path: the vehicle
//             4 m along the wreck, the obstacle cloud one lidar frame of every surface (100 x 75
//             rays, 6 m; the returns within range), the feature cloud the bounded feature map
//             of the scans so far (5 cm voxels), the objective memory empty, the paper's
//             extraction, AquaVis mode, clearance 0.75 m.
//   map400k   a plan over a 400,000-point obstacle map (the wreck's solids sampled every 4 cm,
//             the sea floor every 2 cm to make up the count), features from the built-in scene.
//   extract   ExtractObjectives on the feature map of a whole pass along the wreck, 1 cm voxels
//             (DBSCAN and the memory update only).
//   evaluate  EvaluateTrajectory: the 30-state straight line past the wreck (primitives) against
//             the world's six feature centres.
//   overload  the replan call, open loop at twice the calibrated capacity by default
//             (default_load 2): the server must refuse what it cannot queue, quickly.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "aquavis/load/workload.h"
#include "aquavis/status/status.h"

namespace aquavis::load {

/// (name, one-line description) of every built-in scenario.
std::vector<std::pair<std::string, std::string>> ScenarioNames();

/// The named scenario; INVALID_ARGUMENT naming `field` for an unknown name.
StatusOr<Workload> MakeScenario(const std::string& field, const std::string& name);

}  // namespace aquavis::load

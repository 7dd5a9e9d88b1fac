// The simulated worlds of the experiments (paper, "Experimental Results"): each one is the
// planner's view (a built-in scene: obstacle primitives and the obstacle cloud, the start and the
// goal) plus the simulator's view (the same solids for ray casting, a sea floor box where the
// scene has a floor cloud, and the feature-rich regions the lidar returns points from).
#pragma once

#include <string>
#include <vector>

#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/sim/lidar.h"

namespace aquavis::sim {

struct SimWorld {
  /// What the planner is told: obstacles known from a prior map; the feature cloud is empty (the
  /// lidar senses the features in the closed loop).
  BuiltinScene plan;
  /// What the lidar sees.
  SimScene sim;
  /// Objectives' ground truth: the centres of the feature regions, world frame.
  std::vector<Eigen::Vector3d> feature_centres;
};

/// The paper's Pillars: the built-in "pillars" scene; features on each pillar's face towards the
/// path, 0.9 to 1.5 m above it; the sea floor at z = -1.6 (a box for the lidar, the floor cloud for
/// the planner).
SimWorld PillarsWorld();

/// The paper's Shipwreck: the built-in "shipwreck" scene's solids; features on four patches along
/// the upper strip of the hull's side facing the path (0.1 to 0.6 m above the path, just over the
/// upper edge of a level vehicle's down-tilted view) and two on its deck edge; the sea floor at
/// z = -1.8. (The built-in scene's feature cloud sits lower on the side, where the straight line
/// sees much of it: that scene is the planner's test, this one the paper's experiment.)
SimWorld ShipwreckWorld();

/// "pillars" or "shipwreck"; false for another name.
bool MakeWorld(const std::string& name, SimWorld* world);

}  // namespace aquavis::sim

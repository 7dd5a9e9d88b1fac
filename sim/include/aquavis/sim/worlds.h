// The simulated worlds of the experiments (paper, "Experimental Results"). Each is the ground
// truth the simulator ray-casts and the evaluator judges driven paths against (solids, a sea
// floor box, the feature-rich regions), the mission (a start and legs, each a goal reached in
// turn), and a prior map (a built-in scene's primitives and floor cloud) that only the
// known-obstacles variant of the closed loop gives the planner: by default the planner sees only
// what the vehicle has sensed, as in the paper's unknown environments.
#pragma once

#include <string>
#include <vector>

#include "aquavis/planner/scene.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/sim/lidar.h"

namespace aquavis::sim {

/// One leg of a mission: drive to `goal`. `name` groups the legs in the report ("pass" is where
/// the features are; "descent" and "ascent" the paper's Shipwreck run excludes from its count).
struct Leg {
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  std::string name;
};

struct SimWorld {
  std::string name;
  std::string description;
  Pose start;
  /// Driven in order; the last one's goal is the mission's goal. At least one.
  std::vector<Leg> legs;
  /// The prior map (the built-in scene's obstacles and floor cloud; its feature cloud is empty):
  /// given to the planner only with ClosedLoopOptions::known_obstacles.
  Scene prior;
  /// What the lidar sees, and what the evaluator judges the driven path against.
  SimScene sim;
  /// Objectives' ground truth: the centres of the feature regions, world frame.
  std::vector<Eigen::Vector3d> feature_centres;
  /// Each region's ground-truth surface points (visibility.h's representative points, at most
  /// 16 per region, spread over the region's part of the solid's surface), world frame.
  std::vector<std::vector<Eigen::Vector3d>> feature_points;

  const Eigen::Vector3d& goal() const { return legs.back().goal; }
  /// The ground truth as a planner scene: every solid of `sim` (the floor box included).
  Scene Truth() const;
};

/// The paper's Pillars: three cylinders beside a 12 m line, sparse feature-rich patches on each
/// pillar's face towards the path 0.9 to 1.5 m above it (a level, down-tilted camera cannot see
/// them: the straight-line AquaNav disregards them, AquaVis rolls to bring them into view); the
/// sea floor at z = -1.6. One leg, "pass".
SimWorld PillarsWorld();

/// Pillars with the patches at path height (-0.3 to 0.3 m about it), reported beside the paper's
/// variant: there a straight pass sees them too.
SimWorld PillarsLevelWorld();

/// The paper's Shipwreck: a 9 m hull (keel, deckhouse) on the floor at z = -1.8, features on four
/// patches along the upper strip of the hull's side facing the path and two on its deck edge. The
/// mission as the paper's run: from 2.5 m above the pass, a descent to the wreck ("descent"), a
/// pass along its side ("pass"), an ascent after it ("ascent").
SimWorld ShipwreckWorld();

/// The names MakeWorld knows, in report order.
std::vector<std::string> WorldNames();
/// "pillars", "pillars_level" or "shipwreck"; false for another name.
bool MakeWorld(const std::string& name, SimWorld* world);

}  // namespace aquavis::sim

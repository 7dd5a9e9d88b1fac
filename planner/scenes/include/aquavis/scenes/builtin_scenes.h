// Built-in scenes, deterministic, for the demo, tests, benchmarks and experiments (the
// aquavis::scenes library, beside the planner: the planner itself never includes a scene).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aquavis/planner/pose.h"
#include "aquavis/planner/scene.h"

namespace aquavis {

struct BuiltinScene {
  std::string name;
  std::string description;
  Scene scene;
  Pose start;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
};

/// "pillars": the paper's Pillars environment. A 12 m straight line from (0,0,0) to (12,0,0) along
/// world x at depth z = 0; three pillars (cylinders, radius 0.4 m) at x = 3, 6, 9, y = 2.2; a
/// feature-rich patch on each pillar's face towards the path, 1.2 m above the path, where the
/// 40-degree down-tilted camera of a level Aqua2 cannot see it but a rolled one can; a sea floor at
/// z = -1.6 given as an obstacle point cloud (voxelized at 0.2 m).
BuiltinScene PillarsScene();

/// "open_water": no obstacles; three feature blobs 3 m to the left of the 12 m line, at path
/// depth, so only a turned camera sees them well.
BuiltinScene OpenWaterScene();

/// "shipwreck": a 9 m hull (boxes: hull, keel, deckhouse; 2.4 m wide, 2.4 m tall) lying 3.4 m to
/// the left of the 12 m line on a sea floor, with feature-rich patches along its side facing the
/// path and on its deck edge.
BuiltinScene ShipwreckScene();

/// "clutter": 18 random boxes (0.3 to 1.2 m) in the corridor of the 12 m line, none near the start
/// or the goal, each carrying a feature patch with probability 1/2. Deterministic per seed.
BuiltinScene ClutterScene(std::uint64_t seed);

/// "narrow_passage": a 24 x 24 m wall across the 12 m line at x = 7 whose only opening is a 2.6 x
/// 2.6 m window centred 4.5 m to the left, with a 5 x 5 m cup on the line in front of it, open
/// towards the start: a straight-line initialization is trapped in the cup.
BuiltinScene NarrowPassageScene();

/// Scene by name ("clutter" is seed 1, "clutter:N" seed N; the hard scenes of hard_scenes.h; any
/// name + ".cloud": its surface-cloud form, 5 cm samples, voxel 0.1 m); nullopt when unknown.
std::optional<BuiltinScene> MakeBuiltinScene(std::string_view name);
std::vector<std::string> BuiltinSceneNames();

}  // namespace aquavis

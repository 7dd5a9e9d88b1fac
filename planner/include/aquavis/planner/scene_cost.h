// What building a scene's collision index will hold, computed in one pass over the scene without
// building anything, so that a front end can refuse a request over its limits before any work
// starts (the service's --max-triangles and --max-voxels; docs/hardening.md has the measured
// bytes per triangle and per voxel behind their defaults).
#pragma once

#include <cstddef>

#include "aquavis/planner/scene.h"

namespace aquavis {

struct SceneCost {
  std::size_t triangles = 0;  ///< mesh triangles over all obstacles
  /// An upper bound on the obstacle cloud's occupied voxels, hence on its collision boxes: the
  /// smaller of its point count and the number of voxel cells its bounding box spans at
  /// voxel_size (saturating; 0 for an empty cloud).
  std::size_t voxels = 0;
};

/// The scene must have passed Scene::Validate (finite points, voxel_size > 0).
SceneCost EstimateSceneCost(const Scene& scene);

}  // namespace aquavis

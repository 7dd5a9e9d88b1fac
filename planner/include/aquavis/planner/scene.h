// A scene is plain data: obstacle primitives, an obstacle point cloud voxelized at `voxel_size`,
// and the feature cloud from which visual objectives are extracted. The collision index built
// from it is CollisionWorld (collision_world.h).
#pragma once

#include <string>
#include <vector>

#include "aquavis/planner/obstacle.h"
#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/status.h"

namespace aquavis {

struct Scene {
  std::vector<Obstacle> obstacles;
  /// Obstacle points (world frame). Every occupied voxel of edge `voxel_size` becomes a cube.
  PointCloud obstacle_cloud;
  double voxel_size = 0.1;  ///< metres, > 0 (checked only when obstacle_cloud is non-empty)
  /// Features for objective extraction (world frame). Empty here means "none"; the service maps
  /// an absent feature cloud to the obstacle cloud before the planner sees it.
  PointCloud feature_cloud;

  /// Checks every obstacle, every point (finite) and voxel_size; errors name the field under
  /// `prefix` (e.g. "scene.obstacle_cloud[17]: coordinates must be finite").
  Status Validate(const std::string& prefix = "") const;
};

}  // namespace aquavis

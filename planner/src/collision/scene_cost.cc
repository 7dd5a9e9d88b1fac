#include "aquavis/planner/scene_cost.h"

#include <algorithm>
#include <cmath>

namespace aquavis {

SceneCost EstimateSceneCost(const Scene& scene) {
  SceneCost c;
  for (const Obstacle& o : scene.obstacles) c.triangles += o.triangles.size();
  if (scene.obstacle_points().empty()) return c;
  Eigen::Vector3f lo = scene.obstacle_points().front(), hi = lo;
  for (const Eigen::Vector3f& p : scene.obstacle_points()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Cells per axis (+1: a point on a cell boundary may start the next), multiplied in double so
  // that a tiny voxel size saturates instead of overflowing.
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    cells *= std::floor((double(hi[a]) - double(lo[a])) / scene.voxel_size) + 2;
  }
  const double points = static_cast<double>(scene.obstacle_points().size());
  c.voxels = static_cast<std::size_t>(std::min(points, cells));
  return c;
}

}  // namespace aquavis

#include "aquavis/planner/scene.h"

#include <atomic>

#include "aquavis/planner/field_checks.h"

namespace aquavis {
namespace {
std::atomic<std::uint64_t> scans_made{0};
}  // namespace

std::uint64_t ValidatedScene::ScansMade() { return scans_made.load(std::memory_order_relaxed); }

Status Scene::Validate(const std::string& prefix) const {
  scans_made.fetch_add(1, std::memory_order_relaxed);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (obstacles[i].type == ShapeType::kVoxel) {
      return Status::InvalidArgument(prefix + "obstacles[" + std::to_string(i) + "].type",
                                     "voxels come from obstacle_cloud, not as primitives");
    }
    AQUAVIS_RETURN_IF_ERROR(
        obstacles[i].Validate(prefix + "obstacles[" + std::to_string(i) + "]."));
  }
  if (prepared_obstacles && !obstacle_cloud.empty()) {
    return Status::InvalidArgument(prefix + "obstacle_cloud",
                                   "given both as points and as a prepared cloud");
  }
  if (prepared_features && !feature_cloud.empty()) {
    return Status::InvalidArgument(prefix + "feature_cloud",
                                   "given both as points and as a prepared cloud");
  }
  AQUAVIS_RETURN_IF_ERROR(checks::CheckCloud(prefix + "obstacle_cloud", obstacle_cloud));
  AQUAVIS_RETURN_IF_ERROR(checks::CheckCloud(prefix + "feature_cloud", feature_cloud));
  if (!obstacle_points().empty()) {
    AQUAVIS_RETURN_IF_ERROR(checks::CheckDimension(prefix + "voxel_size", voxel_size));
  }
  AQUAVIS_RETURN_IF_ERROR(interpretation.Validate(prefix + "interpretation."));
  return observations.Validate(prefix + "observations.", obstacle_points());
}

StatusOr<ValidatedScene> ValidatedScene::Check(const Scene& scene, const std::string& prefix) {
  AQUAVIS_RETURN_IF_ERROR(scene.Validate(prefix));
  return ValidatedScene(scene);
}

}  // namespace aquavis

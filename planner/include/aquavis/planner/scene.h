// A scene is plain data: obstacle primitives, an obstacle point cloud voxelized at `voxel_size`,
// and the feature cloud from which visual objectives are extracted. The collision index built
// from it is CollisionWorld (collision_world.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aquavis/planner/map_interpretation.h"
#include "aquavis/planner/observed_space.h"
#include "aquavis/planner/obstacle.h"
#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/prepared_cloud.h"
#include "aquavis/status/status.h"

namespace aquavis {

struct Scene {
  std::vector<Obstacle> obstacles;
  /// Obstacle points (world frame). Every occupied voxel of edge `voxel_size` becomes a cube.
  PointCloud obstacle_cloud;
  double voxel_size = 0.1;  ///< metres, > 0 (checked only when obstacle_cloud is non-empty)
  /// Features for objective extraction (world frame). Empty here means "none"; the service maps
  /// an absent feature cloud to the obstacle cloud before the planner sees it.
  PointCloud feature_cloud;
  /// How the planner and the service read obstacle_cloud as a sensor's map (isolated points,
  /// holes, noise; map_interpretation.h). CollisionWorld::Create itself takes the raw occupancy
  /// unless its options say otherwise.
  MapInterpretationOptions interpretation;
  /// Where the sensor looked (observed_space.h); empty: no statement about unknown space. Plans
  /// are not changed by it; PlanResult::unknown reports how much of the answer lies outside.
  Observations observations;
  /// Instead of obstacle_cloud / feature_cloud (which must then be empty): clouds validated once
  /// and shared between plans, their memoized work reused (prepared_cloud.h). A plan answers the
  /// same whichever form carries the points.
  std::shared_ptr<const PreparedCloud> prepared_obstacles;
  std::shared_ptr<const PreparedCloud> prepared_features;

  /// The obstacle points, from whichever form carries them.
  const PointCloud& obstacle_points() const {
    return prepared_obstacles ? prepared_obstacles->points() : obstacle_cloud;
  }
  /// The feature points, from whichever form carries them.
  const PointCloud& feature_points() const {
    return prepared_features ? prepared_features->points() : feature_cloud;
  }

  /// Checks every obstacle, every point (finite) and voxel_size; errors name the field under
  /// `prefix` (e.g. "scene.obstacle_cloud[17]: coordinates must be finite"), and the
  /// interpretation's ranges. A prepared cloud was checked when it was made; a scene with both
  /// forms of one cloud is refused (field "obstacle_cloud" or "feature_cloud").
  Status Validate(const std::string& prefix = "") const;
};

class ValidatedPlanRequest;

/// A scene that passed Scene::Validate, so that CollisionWorld::Create does not scan its clouds
/// again. It refers to the scene, which must outlive it unchanged: ValidatedPlanRequest::scene()
/// gives one for the request it owns (immutable), Check() for a caller's scene.
class ValidatedScene {
 public:
  /// Scene::Validate(prefix); on success a view of `scene`.
  static StatusOr<ValidatedScene> Check(const Scene& scene, const std::string& prefix = "");
  const Scene& get() const { return *scene_; }

  /// How many times Scene::Validate has run in this process (tests: its clouds are scanned once
  /// per plan).
  static std::uint64_t ScansMade();

 private:
  explicit ValidatedScene(const Scene& scene) : scene_(&scene) {}
  friend class ValidatedPlanRequest;
  const Scene* scene_;
};

}  // namespace aquavis

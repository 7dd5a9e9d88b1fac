// Collision index of a Scene (FCL underneath): signed distances from the robot body at a pose, and
// from the convex hull of the body at two consecutive poses (the swept volume L of Eq. HH_s (4)),
// to the scene's obstacles, with witness points and normal for gradients.
//
// Broadphase: obstacles sit in an FCL dynamic AABB tree. A query with reach r examines only the
// obstacles whose bounding boxes come within r of the query volume's bounding box, so cost grows
// with the obstacles near the query, not with the scene. Voxels from clouds are boxes in the same
// tree (chosen over fcl::OcTree, which gives no signed distance and no per-obstacle identity; see
// docs/benchmarks.md).
//
// Queries take poses inside the workspace (point_cloud.h's kMaxCoordinate, which every scene is
// validated against); beyond it FCL's arithmetic overflows and results are unspecified.
//
// Sign convention: distance > 0 separated, < 0 penetrating (minus the penetration depth).
// `normal` is the unit vector, world frame, along which translating the robot increases the
// distance: d(distance)/d(robot translation) = normal.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <vector>

#include "aquavis/planner/map_interpretation.h"
#include "aquavis/planner/pose.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/planner/scene.h"
#include "aquavis/planner/stop_condition.h"
#include "aquavis/status/status.h"

namespace aquavis {

/// Signed distance between the robot volume and one obstacle.
struct ObstacleDistance {
  std::size_t obstacle = 0;  ///< index into CollisionWorld::obstacles()
  double distance = std::numeric_limits<double>::infinity();    ///< signed, metres
  Eigen::Vector3d point_on_robot = Eigen::Vector3d::Zero();     ///< witness, world frame
  Eigen::Vector3d point_on_obstacle = Eigen::Vector3d::Zero();  ///< witness, world frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();            ///< see file comment
  /// Swept queries: the robot witness is alpha * (support point of the first pose) +
  /// (1 - alpha) * (support point of the second), so a gradient splits between the two states in
  /// these proportions (TrajOpt's continuous collision). 1 for single-pose queries.
  double alpha = 1.0;
  /// Points (world frame) on the body at the first and the second pose with
  /// point_on_robot = alpha * witness_a + (1 - alpha) * witness_b. Attached rigidly to their pose,
  /// their motion along the normal is the distance's derivative (envelope theorem), which gives
  /// the rotation gradients. Single-pose queries: both are point_on_robot.
  Eigen::Vector3d witness_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d witness_b = Eigen::Vector3d::Zero();
};

/// Options of one distance query (FCL CollisionRequest style: documented defaults).
struct DistanceQuery {
  /// Only obstacles within `reach` metres of the robot volume are reported. Infinity means "the
  /// nearest obstacle wherever it is" (found by growing the reach from `initial_reach`).
  double reach = std::numeric_limits<double>::infinity();
  /// Report every obstacle within reach (sorted by distance), not only the nearest.
  bool all_within_reach = false;
  /// With all_within_reach: at most this many, the nearest ones (ties by obstacle index), found by
  /// branch and bound, so dense voxel clouds cost only the narrowphase tests the bound cannot
  /// prune. The same contacts as the full list truncated. 0: no limit.
  std::size_t max_contacts = 0;
  /// With all_within_reach: only obstacles within `band` metres of the nearest one's distance
  /// (the full list filtered, then truncated to max_contacts), so that the branch and bound stops
  /// once the candidates' box gaps pass the nearest distance plus the band. A soft minimum of
  /// temperature beta gives a contact band b farther than the nearest a weight below exp(-b /
  /// beta): what such a caller drops is negligible. Infinity (default): no band.
  double band = std::numeric_limits<double>::infinity();
  /// Swept queries: decompose each witness over the hull's vertices for exact alpha and
  /// witness_a/b (what gradients need; costs up to ~2x per query on flat contacts). Off: alpha from
  /// the two support points, exact when one pose's body owns the witness or for hull edges.
  bool exact_split = false;
  double initial_reach = 0.5;  ///< metres; first search radius when reach is infinite (doubles)
};

struct DistanceResult {
  /// Sorted by increasing distance, ties by obstacle index. Empty when no obstacle is within reach.
  std::vector<ObstacleDistance> contacts;
  /// Number of obstacles whose exact distance was computed (the broadphase's survivors).
  std::size_t narrowphase_tests = 0;

  bool empty() const { return contacts.empty(); }
  /// Smallest signed distance, +infinity when nothing is within reach.
  double min_distance() const {
    return contacts.empty() ? std::numeric_limits<double>::infinity() : contacts.front().distance;
  }
};

/// How the obstacle cloud's occupied voxels become collision objects.
enum class CloudRepresentation {
  /// Default. Occupied voxels merged into disjoint axis-aligned boxes whose union is exactly the
  /// voxelized occupancy (runs along x, rectangles in x-y, boxes in z). Separated distances are
  /// the same as with kVoxelBoxes (distance to a union is the minimum over its parts); a flat
  /// seabed of 100k voxels is a handful of boxes. Chosen by measurement over a Euclidean distance
  /// field and fcl::OcTree (docs/benchmarks.md): exact, conservative by construction, one witness
  /// per box for gradients.
  kMergedBoxes,
  /// Every occupied voxel its own cube: the reference the merged boxes are tested against.
  kVoxelBoxes,
};
/// "merged_boxes", "voxel_boxes" (every planner enum's ToString is lower_snake_case).
const char* ToString(CloudRepresentation representation);

/// How the distance queries find their candidate obstacles (the boxes within reach of a query
/// volume's bounding box). Both give the same candidates, so the same answers; only the time
/// differs.
enum class CandidateIndex {
  /// Default. A static uniform grid of the objects' bounding boxes (cells of at least 0.3 m):
  /// measured side by side against kFclTree on noisy, holed sensor maps of ~20,000 small boxes,
  /// where the tree's traversal was a third of a plan (docs/benchmarks.md, "The candidate
  /// broadphase").
  kGrid,
  /// FCL's dynamic AABB tree with a probe box per query (the index before the grid).
  kFclTree,
};
/// "grid", "fcl_tree".
const char* ToString(CandidateIndex index);

struct CollisionWorldOptions {
  /// Obstacle cloud representation (see CloudRepresentation).
  CloudRepresentation cloud = CloudRepresentation::kMergedBoxes;
  /// The distance queries' broadphase (see CandidateIndex).
  CandidateIndex candidates = CandidateIndex::kGrid;
  /// Occupy every free voxel whose two neighbours along x, y or z are occupied (two passes,
  /// for holes skipped along two axes; a hole two voxels wide along every axis stays open), before
  /// either representation. Surfaces sampled about as densely as the voxels (5 cm samples in 5 cm
  /// voxels) alias into one-voxel holes and slits that nothing can pass but that shred a surface
  /// into thousands of strips; closing them only adds occupancy, so it never adds clearance.
  bool close_single_voxel_gaps = true;
  /// The map-interpretation stage (map_interpretation.h) on the obstacle cloud: isolated points
  /// dropped, holes closed, boxes grown by the noise margin. Default off: the occupancy of every
  /// point's voxel. The planner and the service set it from the request
  /// (ResolveMapInterpretation of Scene::interpretation).
  MapInterpretation interpretation;
  /// Distances closer than this to zero are computed with the penetration solver as well, so the
  /// sign is right at touching contact. Metres.
  double contact_tolerance = 1e-9;
};

/// Metres: the sight line's end tolerance without an obstacle cloud (objective points on the
/// surfaces of primitives and meshes, to float precision).
constexpr double kPrimitiveSightTolerance = 1e-3;

class CollisionWorld {
 public:
  /// Validates the scene (errors name fields under "scene.") and builds the index: primitives as
  /// FCL shapes, meshes as FCL BVH models, the obstacle cloud's occupied voxels as boxes
  /// (options.cloud).
  static StatusOr<CollisionWorld> Create(const Scene& scene,
                                         const CollisionWorldOptions& options = {});
  /// The same, stopping early (status kCancelled, naming the stage) when `stop` fires: checked
  /// after voxelization and every kStopCheckEvery collision objects, so a large index gives up
  /// within milliseconds of a deadline. (FCL's tree build over all objects is one call; its cost
  /// is bounded by the service's request cost limits: convert::Limits, scene_cost.h.)
  static StatusOr<CollisionWorld> Create(const Scene& scene, const CollisionWorldOptions& options,
                                         const StopCondition& stop);
  /// The same for a scene already validated: its clouds are not scanned again.
  static StatusOr<CollisionWorld> Create(const ValidatedScene& scene,
                                         const CollisionWorldOptions& options,
                                         const StopCondition& stop);
  static constexpr std::size_t kStopCheckEvery = 1024;

  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;
  ~CollisionWorld();

  /// Obstacles in index order: the scene's primitives first, then the cloud's boxes (type kVoxel:
  /// single voxels or merged boxes of voxels, see CloudRepresentation).
  const std::vector<Obstacle>& obstacles() const;
  /// Distinct occupied voxels of the obstacle cloud (closed gaps included).
  std::size_t num_voxels() const;
  /// Of these, single-voxel gaps closed (CollisionWorldOptions::close_single_voxel_gaps).
  std::size_t num_closed_gaps() const;
  /// Collision objects made from them (== num_voxels() for kVoxelBoxes).
  std::size_t num_cloud_boxes() const;
  /// What the obstacle cloud was taken as (CollisionWorldOptions::interpretation).
  const MapReport& map_report() const;
  /// The axis-aligned box holding every collision object as built (cloud boxes with their
  /// margins; world frame, metres); empty (isEmpty()) when the scene has no obstacle.
  Eigen::AlignedBox3d bounds() const;

  /// Signed distance from the body box (extents `body_size`) at `pose` to the scene.
  DistanceResult BodyDistance(const Eigen::Vector3d& body_size, const Pose& pose,
                              const DistanceQuery& query = {}) const;
  /// Signed distance from the convex hull of the body at `a` and at `b` (Eq. HH_s (4)'s L) to the
  /// scene.
  DistanceResult SweptDistance(const Eigen::Vector3d& body_size, const Pose& a, const Pose& b,
                               const DistanceQuery& query = {}) const;
  /// True when the open segment from `from` to `to` touches no obstacle (line of sight).
  bool SegmentFree(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  /// A camera's sight line (visibility.h): true when the segment from `eye` to `target` touches
  /// no obstacle short of its last metres: `end_tolerance` of them untested against the obstacle
  /// cloud's boxes, min(end_tolerance, kPrimitiveSightTolerance) against every other shape. The
  /// cloud's boxes count as their voxels occupy space (without the map stage's noise and rim
  /// margins, which keep the body's clearance and say nothing of what hides what). Exact for
  /// every shape (slab, sphere, cylinder and triangle tests).
  bool SightLineFree(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                     double end_tolerance) const;
  /// The sight line's end tolerance this world's geometry warrants (visibility.h): the voxel's
  /// diagonal, sqrt(3) voxel_size, with an obstacle cloud (a point on a mapped surface lies
  /// anywhere in its voxel; SightLineFree applies at most 1 mm of it to other shapes), else
  /// kPrimitiveSightTolerance.
  double sight_tolerance() const;

  /// Reference implementations without the broadphase: every obstacle is tested. For tests and
  /// benchmarks; the results equal the indexed ones.
  DistanceResult BodyDistanceBruteForce(const Eigen::Vector3d& body_size, const Pose& pose,
                                        const DistanceQuery& query = {}) const;
  DistanceResult SweptDistanceBruteForce(const Eigen::Vector3d& body_size, const Pose& a,
                                         const Pose& b, const DistanceQuery& query = {}) const;

 private:
  struct Impl;
  explicit CollisionWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquavis

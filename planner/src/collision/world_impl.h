// The collision world's state and its engine (internal; collision_world.h has the contract).
// Split by concern: world_build.cc builds the index (the cloud's boxes, mesh pieces, FCL objects
// and the broadphase), world_query.cc answers distance queries (candidates, GJK, certificates,
// penetration), sight_lines.cc answers segment and sight-line queries.
#pragma once

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/gjk_solver_type.h>

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "aquavis/planner/collision_world.h"
#include "collision/aabb_grid.h"
#include "collision/swept_witness.h"

namespace aquavis {

struct CollisionWorld::Impl {
  CollisionWorldOptions options;
  std::vector<Obstacle> obstacles;
  // The collision objects' shapes: every obstacle, except that a mesh is one piece per triangle
  // (so that each triangle's distance is certified like any primitive's; FCL's BVH mesh distance
  // overestimated 0.3% of box-to-wall cases by up to 2.5 cm, found by the randomized safety
  // property). owner[k]: the obstacle piece k belongs to.
  std::vector<Obstacle> pieces;
  std::vector<std::size_t> owner;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  internal::AabbGrid grid;  // the candidate queries' broadphase (aabb_grid.h)
  std::size_t num_voxels = 0;
  std::size_t num_cloud_boxes = 0;
  std::size_t num_closed_gaps = 0;
  MapReport map_report;
  Eigen::Vector3d scene_min = Eigen::Vector3d::Zero(), scene_max = Eigen::Vector3d::Zero();
  // The cloud's boxes are obstacles [first_cloud, obstacles.size()): the first cloud_plain grown
  // by the noise margin, the rest (rims) by it and the rim margin (AddCloudBoxes).
  std::size_t first_cloud = 0, cloud_plain = 0;
  double voxel_size = 0;  // 0: no obstacle cloud

  // True when the segment from a to b (world frame) meets piece i: exact for every shape, cloud
  // boxes as their voxels (without Growth) (SightLineFree; sight_lines.cc).
  bool PieceMeetsSegment(std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // How much AddCloudBoxes grew obstacle `i` beyond its voxels (0 for every other shape).
  double Growth(std::size_t i) const {
    if (i < first_cloud) return 0;
    return i - first_cloud < cloud_plain ? map_report.margin
                                         : map_report.margin + map_report.rim_margin;
  }

  // The steps of Create, in order (world_build.cc): the cloud's boxes appended to the obstacles,
  // the pieces (a mesh split into its triangles), the FCL objects and their broadphase.
  Status AddCloudBoxes(const Scene& scene, const StopCondition& stop);
  void SplitIntoPieces();
  Status BuildObjects(const StopCondition& stop);

  // Distance queries (world_query.cc).
  ObstacleDistance GjkDistance(const internal::QueryVolume& q, std::size_t index,
                               fcl::GJKSolverType solver) const;
  // Makes a separated result safe: it stands only if GapAlong its own witness direction confirms
  // it, else the other solver's or the certified gap (a lower bound) replaces it.
  void Certify(const internal::QueryVolume& q, std::size_t index, ObstacleDistance* d) const;
  // The distance to piece `index`, signed (negative: penetration depth), with its normal and the
  // swept witness split; d.obstacle is the piece's owner.
  ObstacleDistance Narrow(const internal::QueryVolume& q, std::size_t index,
                          bool exact_split) const;

  struct Candidate {
    double gap;  // distance between the bounding boxes: a lower bound on the true distance
    std::size_t index;
  };
  // Pieces whose bounding box comes within `reach` of the query's, by increasing gap.
  std::vector<Candidate> Candidates(const internal::QueryVolume& q, double reach) const;
  // Farthest any obstacle AABB can be from the query's AABB: beyond this reach all are candidates.
  double MaxUsefulReach(const internal::QueryVolume& q) const;
  DistanceResult Query(const internal::QueryVolume& q, const DistanceQuery& query) const;
  DistanceResult BruteForce(const internal::QueryVolume& q, const DistanceQuery& query) const;
};

}  // namespace aquavis

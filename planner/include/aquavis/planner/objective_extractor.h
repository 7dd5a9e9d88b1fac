// Visual objectives from a feature cloud: DBSCAN, then the centroid (mean of core and border
// points) of each cluster, then the bounded memory update; user-defined objectives (e.g. coral
// positions from a detector) are kept beside the memory and never evicted.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "aquavis/planner/dbscan.h"
#include "aquavis/planner/objective_memory.h"
#include "aquavis/planner/objective_points.h"
#include "aquavis/planner/point_cloud.h"
#include "aquavis/status/status.h"

namespace aquavis {

struct ExtractionOptions {
  DbscanOptions dbscan;
  NeighborIndex index = NeighborIndex::kGrid;
  /// Voxel-filter edge applied to the feature cloud before DBSCAN (PCL VoxelGrid), metres;
  /// 0 disables it (default: exact DBSCAN on the raw points).
  double prefilter_voxel = 0.0;
  /// Representative points kept per cluster (visibility.h), in [1, kMaxObjectivePoints]: a
  /// farthest-point subsample of the cluster, deterministic (it starts from the cluster's point
  /// farthest from its centroid, ties by index). Default 16: a patch of 0.4 m keeps points about
  /// 0.1 m apart, a ring round a pillar keeps one every 22 degrees.
  int objective_points = 16;

  /// The ranges of these options, named as the proto's ExtractionOptions names them under
  /// `prefix`: prefix + "eps", "min_points" (dbscan), "prefilter_voxel" (finite, >= 0),
  /// "objective_points" ([1, kMaxObjectivePoints]).
  Status Validate(const std::string& prefix = "") const;
};

struct ExtractionResult {
  std::vector<Eigen::Vector3d> centroids;  ///< this frame's clusters, in cluster-id order
  /// The same clusters with their representative points (ExtractionOptions::objective_points).
  std::vector<ObjectivePoints> objectives;
  std::vector<int> cluster_sizes;
  MemoryUpdateReport memory_report;
  std::size_t points_used = 0;  ///< after the optional prefilter
};

/// Runs DBSCAN on `features`, returns the centroids and applies them to `memory`.
StatusOr<ExtractionResult> ExtractObjectives(const PointCloud& features,
                                             const ExtractionOptions& options,
                                             ObjectiveMemory* memory);

/// Cluster centroids of a labelled cloud (labels from Dbscan), in cluster-id order.
std::vector<Eigen::Vector3d> ClusterCentroids(const PointCloud& points, const DbscanResult& result,
                                              std::vector<int>* sizes = nullptr);

/// Each cluster's centroid, up to `max_points` representative points (the farthest-point
/// subsample of ExtractionOptions::objective_points) and their normals (SurfaceNormals over the
/// cluster's points within `normal_radius`; ExtractObjectives passes DBSCAN's eps, the scale the
/// cluster was found at), in cluster-id order.
std::vector<ObjectivePoints> ClusterObjectives(const PointCloud& points, const DbscanResult& result,
                                               int max_points, double normal_radius);
/// The objectives the planner uses: memory positions followed by the user-defined ones.
/// User objectives must be finite (error names "user_objectives[i]").
StatusOr<std::vector<Eigen::Vector3d>> CombineObjectives(
    const ObjectiveMemory& memory, const std::vector<Eigen::Vector3d>& user_objectives);

/// The same with the memory's representative points and normals, then the user objectives with
/// theirs (a user objective without points: its centre alone). Errors name
/// "user_objectives[i]" (the centre, "coordinates must be finite") and
/// "user_objectives[i].points" / ".normals" (CheckObjectivePoints).
StatusOr<std::vector<ObjectivePoints>> CombineObjectivePoints(
    const ObjectiveMemory& memory, const std::vector<ObjectivePoints>& user_objectives);
/// PCL VoxelGrid filter (centroid per occupied voxel). Points must be finite and the cloud's box
/// at most 2^31 - 1 cells of edge `voxel` (ExtractObjectives checks both).
PointCloud VoxelFilter(const PointCloud& points, double voxel);

}  // namespace aquavis

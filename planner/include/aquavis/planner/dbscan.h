// Exact DBSCAN (Ester et al., KDD 1996) on 3D points.
//
// Definitions (as in the paper and scikit-learn): N(p) = { q : |p - q| <= eps } includes p itself;
// p is a core point when |N(p)| >= min_points; clusters are the connected components of core
// points under "within eps"; a non-core point within eps of some core point is a border point and
// joins the cluster of its lowest-index core neighbour (deterministic; border points reachable
// from two clusters may legitimately go to either); the rest is noise (label -1). Clusters are
// numbered 0.. in order of their lowest point index.
#pragma once

#include <cstdint>
#include <vector>

#include "aquavis/planner/point_cloud.h"
#include "aquavis/status/status.h"

namespace aquavis {

struct DbscanOptions {
  double eps = 0.2;    ///< neighbourhood radius, metres, > 0 (paper: 0.2 m)
  int min_points = 5;  ///< |N(p)| threshold for a core point, >= 1 (paper: 5)

  /// The ranges above; errors name `prefix` + "eps" / "min_points".
  Status Validate(const std::string& prefix = "") const;
};

/// Neighbour structures. Both give identical labels; kGrid is the default because it is faster
/// (docs/benchmarks.md).
enum class NeighborIndex {
  kGrid,        ///< hashed uniform grid with cell edge eps: 27 cells per query
  kPclKdTree,   ///< PCL's KdTreeFLANN radius search
  kBruteForce,  ///< O(n^2), the reference for tests
};

/// "grid", "pcl_kdtree", "brute_force".
const char* ToString(NeighborIndex index);

struct DbscanResult {
  std::vector<int> labels;         ///< per point: cluster id >= 0, or -1 for noise
  std::vector<std::uint8_t> core;  ///< per point: 1 when core
  int num_clusters = 0;
};

/// Errors: "eps: must be finite and > 0", "min_points: must be >= 1", "points[i]: coordinates
/// must be finite", grid cell coordinates that overflow (eps tiny against the cloud's extent).
/// An empty cloud gives an empty result, not an error.
StatusOr<DbscanResult> Dbscan(const PointCloud& points, const DbscanOptions& params,
                              NeighborIndex index = NeighborIndex::kGrid);

}  // namespace aquavis

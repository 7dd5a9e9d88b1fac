// Voxelization of an obstacle cloud and occupancy-exact compression of the occupied voxels into
// axis-aligned boxes (internal to CollisionWorld).
//
// Voxel (i, j, k) of edge v is the cell [i v, (i+1) v) x [j v, (j+1) v) x [k v, (k+1) v); it is
// occupied when a point of the cloud falls in it. Merging is greedy and exact: runs of occupied
// voxels along x, then runs with equal x-extent stacked along y into rectangles, then rectangles
// with equal x-y extent stacked along z into boxes. The boxes are disjoint and their union is
// exactly the union of the occupied voxels, so the signed distance from any separated body to the
// union of the boxes equals the distance to the union of the voxels (the minimum over either
// family). A flat seabed becomes a few boxes; a rough surface compresses less.
//
// Cost: O(P) for P points (a 3-pass radix sort on packed 64-bit keys when every axis spans fewer
// than 2^21 voxels, std::sort otherwise) plus O(V log V) on the V occupied voxels for the rectangle
// and box passes. The output order is a pure function of the cloud's set of occupied voxels, so
// obstacle indices are deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "aquavis/planner/map_interpretation.h"
#include "aquavis/planner/point_cloud.h"
#include "aquavis/status/status.h"
#include "collision/map_stage.h"

namespace aquavis::internal {

/// A box of voxels: inclusive integer voxel index ranges lo..hi along each axis.
struct VoxelBox {
  std::array<std::int64_t, 3> lo{}, hi{};
};

struct VoxelBoxes {
  std::size_t num_voxels = 0;  ///< distinct occupied voxels (gaps closed included)
  std::size_t filled = 0;      ///< of which single-voxel gaps closed
  std::vector<VoxelBox> boxes;
  std::vector<VoxelBox> rim_boxes;  ///< the rims' voxels (map_interpretation.h, step 5), merged
  MapReport report;  ///< the interpretation's counts (interpreted = false when `map` is off)
};

/// The part of voxelization that depends only on the points and the voxel size (memoized per
/// PreparedCloud): the occupied voxels, distinct, in (z, y, x) order, with each one's point count.
struct Occupancy {
  std::vector<VoxelKey> keys;
  std::vector<std::uint32_t> counts;  ///< points in keys[i] (saturating at 2^32 - 1)
  VoxelKey lo{}, hi{};                ///< the points' voxel range, inclusive
  std::size_t points = 0;
  std::size_t bytes() const;
};

/// Every point's voxel of edge `voxel_size` (> 0), counted. Errors (field "scene.voxel_size")
/// when the grid index overflows.
StatusOr<Occupancy> CountVoxels(const PointCloud& cloud, double voxel_size);

/// The interpretation's steps that do not depend on the request's start and goal (steps 1, 2,
/// 2b and 3: isolated points, single gaps, surfaces, holes), memoized per PreparedCloud; edges
/// and rims (which keep clear of the start and the goal) follow in FinishVoxels.
struct InterpretedVoxels {
  std::vector<VoxelKey> voxels;    ///< distinct, in (z, y, x) order
  std::vector<VoxelKey> surface;   ///< before hole closing, when map.edge_margin > 0
  std::optional<RimClasses> rims;  ///< ClassifyRims(voxels), when rims apply and edges do not
  MapReport report;
  std::size_t filled = 0;
  std::size_t bytes() const;
};
InterpretedVoxels InterpretOccupancy(const Occupancy& occupancy, double voxel_size, bool close_gaps,
                                     const MapInterpretation& map);
StatusOr<VoxelBoxes> FinishVoxels(InterpretedVoxels in, double voxel_size, bool merge,
                                  const MapInterpretation& map);

/// VoxelizeCloud from counted voxels: VoxelizeCloud(c, v, ...) is
/// VoxelizeOccupancy(CountVoxels(c, v), v, ...), the same boxes and report.
StatusOr<VoxelBoxes> VoxelizeOccupancy(const Occupancy& occupancy, double voxel_size, bool merge,
                                       bool close_gaps, const MapInterpretation& map = {});

/// Voxelizes `cloud` at edge `voxel_size` (> 0, validated by the caller). With `close_gaps`, every
/// free voxel whose two neighbours along x, y or z are both occupied becomes occupied too (two
/// passes, for holes skipped along two axes): surfaces sampled about as densely as the voxels
/// alias into holes and slits one voxel wide, which nothing can pass but which break the merge into
/// strips; closing only adds occupancy, so it never adds clearance. With `merge`, the occupied
/// voxels are merged into boxes as described above; without, each voxel is its own box (in z, y, x
/// order). With `map` enabled, the map-interpretation stage (map_interpretation.h) runs on the
/// voxels: spacing and isolated points before the single gaps, hole closing after them (its margin
/// is the caller's to apply to the boxes). Errors (field "scene.voxel_size") when the grid index
/// overflows.
StatusOr<VoxelBoxes> VoxelizeCloud(const PointCloud& cloud, double voxel_size, bool merge,
                                   bool close_gaps, const MapInterpretation& map = {});

}  // namespace aquavis::internal

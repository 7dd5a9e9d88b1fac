// The steps of the map-interpretation stage (map_interpretation.h) on occupied voxels, each
// testable alone; VoxelizeCloud (voxel_boxes.h) runs them in order. Internal to the planner.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "aquavis/planner/map_interpretation.h"

namespace aquavis::internal {

/// Voxel (i, j, k): the cell [i v, (i+1) v) x [j v, (j+1) v) x [k v, (k+1) v).
using VoxelKey = std::array<std::int64_t, 3>;

/// (z, y, x) lexicographic order, the order of every voxel list here.
bool VoxelBefore(const VoxelKey& a, const VoxelKey& b);

/// Occupancy look-ups over a sorted, distinct voxel list: a bit grid over its bounding box grown
/// by `pad` voxels when that has at most kMaxBits cells, else binary search on the list (the list
/// must outlive the object).
class VoxelOccupancy {
 public:
  static constexpr std::uint64_t kMaxBits = std::uint64_t{1} << 27;  // 16 MiB
  VoxelOccupancy(const std::vector<VoxelKey>& sorted, std::int64_t pad);
  bool Has(const VoxelKey& k) const;
  /// With a bit grid: sets k's bit, true when it was clear (false outside the grid). Without one:
  /// always true (callers sort and deduplicate).
  bool Insert(const VoxelKey& k);

  /// The bit grid's linear indices, for walks that stay inside the grid (k within the list's
  /// bounding box grown by `pad`): index(k + t d) = index(k) + t Stride(d).
  bool dense() const { return !bits_.empty(); }
  std::int64_t IndexOf(const VoxelKey& k) const;
  std::int64_t Stride(const VoxelKey& d) const {
    return (d[2] * dims_[1] + d[1]) * dims_[0] + d[0];
  }
  bool Test(std::int64_t i) const {
    const auto u = static_cast<std::uint64_t>(i);
    return ((bits_[u >> 6] >> (u & 63)) & 1) != 0;
  }
  /// Bits i .. i + n - 1 (n <= 57) of the bit grid, bit j of the result for index i + j.
  std::uint64_t Bits(std::int64_t i, int n) const {
    const auto u = static_cast<std::uint64_t>(i);
    const std::size_t w = u >> 6;
    const unsigned shift = u & 63;
    std::uint64_t v = bits_[w] >> shift;
    if (shift + static_cast<unsigned>(n) > 64 && w + 1 < bits_.size()) {
      v |= bits_[w + 1] << (64 - shift);
    }
    return v & ((std::uint64_t{1} << n) - 1);
  }
  bool InsertIndex(std::int64_t i) {
    const auto u = static_cast<std::uint64_t>(i);
    const std::uint64_t bit = std::uint64_t{1} << (u & 63);
    if ((bits_[u >> 6] & bit) != 0) return false;
    bits_[u >> 6] |= bit;
    return true;
  }

 private:
  const std::vector<VoxelKey>* list_;
  VoxelKey lo_{}, dims_{};
  std::vector<std::uint64_t> bits_;  // empty: binary search
  bool Index(const VoxelKey& k, std::uint64_t* i) const;
};

/// Step 1: the map's point spacing, metres (map_interpretation.h). `counts[i]` is the number of
/// points in `sorted[i]`. 0 for an empty list.
double MeasureSpacing(const std::vector<VoxelKey>& sorted, const std::vector<std::uint32_t>& counts,
                      double voxel);

struct IsolatedRemoval {
  std::size_t voxels = 0, points = 0;  ///< dropped
};
/// Step 2: drops every voxel whose neighbourhood (3 x 3 x 3 cells of edge `radius` around the cell
/// of its centre) holds fewer than `min_points` points; keeps the order. min_points <= 1: nothing.
IsolatedRemoval RemoveIsolated(std::vector<VoxelKey>* sorted, std::vector<std::uint32_t>* counts,
                               double voxel, double radius, int min_points);

/// Step 2b (map_interpretation.h): the closing of the occupancy by the 3 x 3 x 3 voxel cube
/// (dilation, then erosion). Adds every free voxel that no free 3 x 3 x 3 block of voxels contains
/// and nothing else; a free voxel inside such a block stays free. Returns the voxels added;
/// *sorted stays sorted and distinct. Six word-parallel passes on a bit grid over the bounding
/// box grown by 2 voxels, each axis's empty runs longer than 4 voxels shrunk to 4 (which changes
/// no answer: a voxel's closing depends on the occupancy within 2 of it), so clusters far apart
/// cost their own extent. When even that grid would exceed VoxelOccupancy::kMaxBits cells (a
/// scatter of voxels with distinct coordinates over kilometres), nothing is changed and nullopt
/// returned: memory stays bounded by the bit grid's 16 MiB, and the caller closes single gaps.
std::optional<std::size_t> CloseSurfaces(std::vector<VoxelKey>* sorted);
/// The same on sorted lists (six merge passes, up to 27 times the voxels in memory): the
/// reference the bit grid is tested against, not used by the stage.
std::size_t CloseSurfacesByLists(std::vector<VoxelKey>* sorted);

/// Step 3: closes holes narrower than `span` (map_interpretation.h), the surface continuing
/// within `slack` voxels on both sides. Returns the voxels added; *sorted stays sorted, distinct.
std::size_t CloseHoles(std::vector<VoxelKey>* sorted, double voxel, double span, double margin,
                       int slack);

/// Bounds of the stage's work in voxels: holes are closed up to min(hole_span, kMaxHoleVoxels
/// voxels) across, edges grow by at most kMaxEdgeVoxels voxels (MapReport gives what was applied).
constexpr double kMaxHoleVoxels = 64;
constexpr double kMaxEdgeVoxels = 8;

/// A voxel is at a surface's edge when its block (2 kEdgeBlock + 1 voxels a side) holds fewer
/// occupied voxels than kEdgeShare of the map's median block: a plane's straight edge holds
/// (kEdgeBlock + 1) / (2 kEdgeBlock + 1) = 0.6 of its interior.
constexpr int kEdgeBlock = 2;
constexpr double kEdgeShare = 0.7;
/// Edges grow within this many voxels of their surface's plane (PCA of the block).
constexpr double kEdgeThickness = 0.75;

/// Step 4: every voxel of `surface` (the occupancy before hole closing) at a surface's edge
/// (kEdgeShare) whose outward neighbours are still free in *sorted (the occupancy after closing)
/// grows by `radius` metres within its plane, outward. Returns the voxels added to *sorted, which
/// stays sorted and distinct.
/// No voxel whose cube comes within `keep_radius` of a `keep_clear` point is added.
std::size_t DilateEdges(std::vector<VoxelKey>* sorted, const std::vector<VoxelKey>& surface,
                        double voxel, double radius,
                        const std::vector<Eigen::Vector3d>& keep_clear = {},
                        double keep_radius = 0);

/// Step 5 (map_interpretation.h): thin structures' ends and surfaces' rims. Of the voxels whose
/// block holds fewer occupied voxels than kEdgeShare of the map's median and projects onto fewer
/// than kRimFootprint cells of its 5 x 5 footprint along each axis, those of a thin
/// structure (block eigenvalues l0 <= l1 <= l2, voxels squared: l1 < kLineWidth + 2 l0, the
/// cross-section thin or round; l2 >= kLineLength and l2 >= kLineAspect l1)
/// at its end (block mean at least kLineEndShift voxels along the axis) are continued along the
/// axis by `line_end_margin` metres past the structure's last voxel (stopping at an occupied
/// voxel), or up to the occupancy the axis meets within kLineBridge metres (a structure stands
/// on something); the others are rims, moved
/// out of *sorted into RimSplit::rims. *sorted stays sorted and distinct. No voxel within
/// keep_radius + sqrt(3) rim_margin of a `keep_clear` point is a rim, none within keep_radius is
/// added.
constexpr std::size_t kRimSample = 4096;  ///< voxels sampled for the map's median block count
constexpr int kRimFootprint = 20;  ///< of 25: a rim's block projects onto less along every axis
constexpr double kLineWidth = 0.3;
constexpr double kLineAspect = 2.5;
constexpr double kLineLength = 0.5;
constexpr double kLineEndShift = 0.5;
constexpr double kLineBridge = 3.0;  ///< metres: a line end meeting occupancy this near joins it
struct RimSplit {
  std::vector<VoxelKey> rims;       ///< sorted
  std::size_t line_end_voxels = 0;  ///< added to *sorted
};
/// The part of SplitRims that does not depend on keep_clear: the low voxels (sparse block,
/// small footprint) by index into the sorted list, whether each lies on a line, and its end's
/// direction (zero: no clear end). Memoized with the interpreted voxels (voxel_boxes.h).
struct RimClasses {
  std::vector<std::uint32_t> low;  ///< ascending
  std::vector<bool> line;
  std::vector<Eigen::Vector3d> end;
  std::size_t bytes() const;
};
RimClasses ClassifyRims(const std::vector<VoxelKey>& sorted);
/// `classes`: ClassifyRims(*sorted), when the caller has it (null: computed here).
RimSplit SplitRims(std::vector<VoxelKey>* sorted, double voxel, double rim_margin,
                   double line_end_margin, const std::vector<Eigen::Vector3d>& keep_clear = {},
                   double keep_radius = 0, const RimClasses* classes = nullptr);

}  // namespace aquavis::internal

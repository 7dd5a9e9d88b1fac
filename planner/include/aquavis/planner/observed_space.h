// Unknown space: where the caller's sensor looked, and how much of a plan's swept volume lies in
// space no sensor has seen.
//
// A map from stereo VIO or a sonar says where surfaces are, not where water is: beyond the
// mapped surfaces, and wherever the sensor never looked, the space is unknown, and a plan through
// it is safe only against the map. Optionally the caller says where its sensor looked:
//  - scans: a sensor origin and a range of obstacle_cloud points it returned. The segment from the
//    origin to each point crossed free water up to the point's surface, so every cell of the
//    observation grid (edge h = Observations::voxel_size) the open segment passes through, up to
//    and excluding the cell of the point, is observed (Amanatides and Woo's grid traversal);
//  - free_points: points the caller knows to be in observed free water (an occupancy map's free
//    cells, as octomap keeps them); each marks its cell observed;
//  - every obstacle_cloud point's cell is observed too (a surface that was seen).
// A cell a ray only grazes counts as observed: the grid is the resolution of the statement.
//
// The measure (UnknownSpaceReport): for each segment from state k to k + 1 of the trajectory, the
// follower's continuous motion (position linear, orientation slerp; motion_clearance.h) is
// sampled at steps of at most h / 2 along the motion, the body box at each sample on a grid of at
// most h / 2 spacing (its faces included), and the segment's unknown fraction is the share of
// those samples whose cell is not observed (a sample outside the grid is not observed). A plan is
// reported, not changed: the safety promise stays against the interpreted map
// (map_interpretation.h), and this says how much of it rests on space nobody has seen.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/pose.h"
#include "aquavis/status/status.h"

namespace aquavis {

/// The largest observation grid, cells (a bitset of 32 MiB); larger requests are refused with
/// an error naming observations.voxel_size, never coarsened silently.
constexpr std::uint64_t kMaxObservationCells = std::uint64_t{1} << 28;

/// The largest traversal work, cells stepped over all rays (bounded by the sum of the rays'
/// Manhattan lengths in cells, computed when validating): about a second at most, refused beyond.
constexpr std::uint64_t kMaxRaySteps = std::uint64_t{1} << 28;

/// The default observation cell edge, metres, when Observations::voxel_size is 0: chosen by
/// measurement (docs/benchmarks.md, "Unknown space"): at 1M points a quarter of 0.1 m cells'
/// rays and a third of their build time, and a cell still smaller than the body's width.
constexpr double kDefaultObservationVoxel = 0.2;

/// One sensor scan: the points [first, first + count) of the scene's obstacle_cloud were returned
/// by a sensor at `origin` (world frame, metres).
struct SensorScan {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::size_t first = 0;
  std::size_t count = 0;
};

/// Where the sensor looked (proto Scene.observations). Empty (no scans, no free points): no
/// statement about unknown space is made.
struct Observations {
  std::vector<SensorScan> scans;
  PointCloud free_points;  ///< world frame, metres: points in observed free water
  /// Observation cell edge, metres, in [0.02, 10]; 0: kDefaultObservationVoxel.
  double voxel_size = 0;

  bool empty() const { return scans.empty() && free_points.empty(); }
  /// kDefaultObservationVoxel when voxel_size is 0.
  double CellSize() const { return voxel_size > 0 ? voxel_size : kDefaultObservationVoxel; }
  /// Ranges, origins, point ranges within `obstacle_cloud` and not overlapping, the grid's size
  /// (at most kMaxObservationCells over the box of the origins, the free points and
  /// `obstacle_cloud`) and the rays' work (at most kMaxRaySteps). Errors under `prefix`
  /// ("scene.observations.scans[2].count: ...").
  Status Validate(const std::string& prefix, const PointCloud& obstacle_cloud) const;
};

/// The observed cells of a validated Observations (see the header comment).
class ObservedSpace {
 public:
  /// Casts every scan's rays (one per distinct end cell and scan) and marks the free points and
  /// the obstacle cloud's cells. `observations` must have passed Validate with this cloud.
  ObservedSpace(const Observations& observations, const PointCloud& obstacle_cloud);

  /// True when p's cell is observed; false outside the grid.
  bool Observed(const Eigen::Vector3d& p) const;
  double cell() const { return cell_; }
  std::uint64_t observed_cells() const { return observed_; }
  std::uint64_t rays() const { return rays_; }  ///< rays cast (distinct end cells per scan)

  /// Marks every cell the segment from a to b passes through, b's own cell excluded (public for
  /// its test against a dense sampling of the segment). Both ends must lie in the grid.
  void MarkRay(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

 private:
  std::int64_t Index(const Eigen::Vector3i& c) const;
  Eigen::Vector3i RawCell(const Eigen::Vector3d& p) const;  ///< unclamped
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;   ///< clamped into the grid
  bool Inside(const Eigen::Vector3i& c) const;
  void Mark(std::int64_t index);
  void CastScan(const SensorScan& scan, const PointCloud& cloud, std::vector<std::uint64_t>* ends);

  double cell_ = kDefaultObservationVoxel;
  double inv_cell_ = 1.0 / kDefaultObservationVoxel;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();  ///< the grid's corner
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint64_t> bits_;
  std::uint64_t observed_ = 0;
  std::uint64_t rays_ = 0;
};

/// How much of a plan lies in unknown space (proto PlanResponse.unknown).
struct UnknownSpaceReport {
  bool measured = false;  ///< observations were given (else nothing below is set)
  double cell = 0;        ///< observation cell edge as applied, metres
  std::uint64_t observed_cells = 0;
  std::uint64_t rays = 0;
  /// Per segment (state k to k + 1), the unknown fraction of its swept volume, in [0, 1].
  std::vector<double> segment_unknown;
  int worst_segment = -1;  ///< the segment of the largest fraction (-1: none has any)
  double worst = 0;        ///< that fraction
  double overall = 0;      ///< unknown samples over all samples of the trajectory
  double seconds = 0;      ///< building the grid and measuring, wall time
};

/// The measure of the header comment for a box body of full extents `body_size`.
UnknownSpaceReport MeasureUnknownSpace(const ObservedSpace& space, const Trajectory& trajectory,
                                       const Eigen::Vector3d& body_size);
/// The same from validated observations of `obstacle_cloud`: the grid built, the trajectory
/// measured, `seconds` the wall time of both. Not measured (measured = false) when
/// `observations` is empty. What the planner and the service's evaluation report.
UnknownSpaceReport MeasureUnknownSpace(const Observations& observations,
                                       const PointCloud& obstacle_cloud,
                                       const Trajectory& trajectory,
                                       const Eigen::Vector3d& body_size);

}  // namespace aquavis

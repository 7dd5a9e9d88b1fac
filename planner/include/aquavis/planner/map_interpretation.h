// Map interpretation: how an obstacle cloud as a vehicle's sensor gives it (stereo VIO, sonar:
// holes where the surface has no texture, noise, stray points) becomes the occupancy the
// collision world plans against. One explicit stage between the request's cloud and the voxel
// boxes (collision_world.h), applied to the occupied voxels of edge v = Scene::voxel_size:
//
//  1. Spacing. The map's own point spacing s is measured: the median, over a deterministic sample
//     of at most kSpacingSample occupied voxels, of the distance to the nearest other occupied
//     voxel; where that is adjacent (the samples are denser than the voxels), s = v / sqrt(n) with
//     n the mean number of points in the sampled voxels. An estimate to the voxel's resolution.
//  2. Isolated points. A voxel's neighbourhood is the block of 3 x 3 x 3 cells of edge
//     r = isolated_radius (auto: max(2 v, 3 s)) around the cell that holds its centre, so it
//     contains every point within r of that centre (and none beyond 2 sqrt(3) r). A voxel whose
//     neighbourhood holds fewer than isolated_min_points points (its own included) is dropped with
//     its points: a stray point near the goal no longer refuses a plan. A real obstacle seen by
//     fewer points than that within r of each other is taken as noise too; isolated_min_points = 0
//     keeps every point.
//  2b. Surfaces (close_surfaces, default on). Noise spreads a surface's samples over a ragged
//     layer one to three voxels thick, with dents, pits and slits between its voxels, and the
//     exact merge breaks such a layer into thousands of small boxes that every distance query
//     meets (19,644 boxes on a holed, noisy seabed map whose dense form has 269). The occupancy
//     is closed by the 3 x 3 x 3 voxel cube (dilated by it, then eroded): a free voxel becomes
//     occupied exactly when no free 3 x 3 x 3 block of voxels contains it. What it adds lies
//     within one voxel (Chebyshev) of the occupancy, in dents and slits at most two voxels across
//     and in concave corners, so a distance shrinks by less than a voxel's diagonal and only near
//     such a dent; an opening at least three voxels wide keeps its width, and convex shapes are
//     unchanged. It subsumes the single-voxel gaps. Closing only adds occupancy. Its bit grid is
//     bounded (16 MiB): a map scattered so widely that even its compressed grid exceeds that is
//     closed by single gaps only (MapReport: voxels_surface_closed 0, voxels_single_gaps > 0).
//  3. Holes. An untextured patch leaves a hole in the mapped surface that the optimizer would hug
//     or pass through. A gap narrower than the body's smallest extent plus twice the clearance,
//     L = min(body_size) + 2 d_safe (1.33 m for aqua2), can never be passed, so closing it loses no
//     path through it. Along each of the 13 lattice directions d (axes, face and body diagonals),
//     a free run between occupied voxels u and w = u + (k + 1) d is filled when
//       - the surface continues along d on both sides: one of u - j d and w + j d, j = 1..c, is
//         occupied (c = max(1, ceil(s / v))), so a run across a concave corner, between two thin
//         columns or from a surface into open water is not a hole in a surface; and
//       - every point the two voxels can hold is closer than hole_span to every point of the other:
//         v (|(k + 1) d| + sqrt(3)) + 2 margin < hole_span (auto: L). A gap at least hole_span wide
//         is therefore never closed, whatever its orientation.
//     Closing only adds occupancy (after the single-voxel gaps of CollisionWorldOptions).
//  4. Edges (opt in: edge_margin > 0). A hole over a convex edge or corner leaves nothing to close
//     between (every lattice line between the remaining samples passes inside the object), yet
//     the true surface stands up to the spot's radius beyond them. A voxel of the occupancy before
//     closing is at a surface's edge when its block (5 x 5 x 5 voxels) holds fewer occupied voxels
//     than kEdgeShare (0.7) of the map's median block (a plane's straight edge holds 0.6 of its
//     interior); where its outward side (away from the block's centroid, in the plane of least
//     variance) stayed open after closing, the surface is continued by edge_margin in that plane.
//     The price: a real opening in a sheet narrows by up to 2 edge_margin.
//  5. Rims and thin ends (spot_size > 0, default kSpotSize = 0.5 m: the largest untextured spot
//     the map is taken to have). A spot over a convex edge or corner, or over a column's end,
//     removes surface that no lattice line between the remaining samples passes through. Among
//     the voxels of the occupancy after steps 3 and 4 whose block (5 x 5 x 5) holds fewer than
//     kEdgeShare of the map's median and projects onto fewer than 20 of its 25 footprint cells
//     along every axis (a surface's interior covers its footprint however thick noise makes it):
//       - a thin structure's (block eigenvalues: cross-section narrow or round, the axis 2.5 times
//         longer) end continues along its axis by spot_size past its last voxel, stopping at
//         anything occupied: the column's hidden top is there; where the axis meets occupancy
//         within 3 m (kLineBridge), the end continues all the way to it: a column whose foot no
//         sample saw stands on the seabed below;
//       - the others are rims and keep RimMargin = spot_size / 2 more clearance: a surface point
//         a spot hid lies within spot / 2 of the samples at the hole's rim, so a body that keeps
//         clearance + spot / 2 from them keeps the clearance from it, from any direction.
//     Not a rim: a hole's edge whose block holds two faces (a spot over a box's convex edge):
//     there the 13-direction closing along the edge and the rims of the faces beside it are all
//     that act, and a 0.6 m spot on a 1 m box's corner leaves poses the map allows 0.53 m from
//     the true corner (docs/benchmarks.md). Nothing within the keep-clear radius
//     (plus the margins) of the start or the goal is grown. The price: a real opening bounded
//     by sheet edges (not box edges) narrows by spot_size.
//  6. Noise. A stated sensor noise sigma (metres, one standard deviation) inflates every cloud box
//     by margin = noise_k * sigma on each side (default k = 1, chosen by measurement: noisy
//     samples in front of the surface already pull the voxels' envelope towards the vehicle; see
//     docs/benchmarks.md), so the clearance holds against a surface that far behind its samples.
//
// The stage is deterministic (a pure function of the set of points and the settings). Its cost is
// linear in the occupied voxels (docs/benchmarks.md, "Maps as the vehicle has them").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aquavis/planner/obstacle.h"
#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/status/status.h"

namespace aquavis {

/// The default MapInterpretationOptions::spot_size, metres.
constexpr double kSpotSize = 0.5;

/// The request's choices (proto Scene.interpretation); every default documented here.
struct MapInterpretationOptions {
  bool enabled = true;  ///< false: the raw occupancy (every point's voxel, single gaps closed)
  /// Points a voxel's neighbourhood must hold (itself included) to be kept, >= 0; 0 or 1: none
  /// dropped. Default 3: single stray points and pairs go, a line of samples stays.
  int isolated_min_points = 3;
  /// Neighbourhood cell edge r, metres, >= 0; 0: auto, max(2 voxel_size, 3 measured spacing).
  double isolated_radius = 0;
  /// Holes narrower than this are closed, metres, >= 0 (0: none closed). Absent: the lossless
  /// bound LosslessHoleSpan(robot) = min(body_size) + 2 clearance.
  std::optional<double> hole_span;
  /// Surface edges grow by this, metres, in [0, 1]. Default 0 (not grown): measured side by side
  /// (docs/benchmarks.md, "Maps as the vehicle has them"), 0.5 m covers holes over convex corners
  /// of the 0.5 m spots but costs planning time and refuses some combined maps; opt in for maps
  /// with large untextured spots over small objects.
  double edge_margin = 0;
  /// The largest untextured spot the map may have, metres, in [0, 2] (step 5): rims keep
  /// RimMargin(spot_size) more clearance and thin structures' ends continue by spot_size.
  /// 0: neither. Default kSpotSize, chosen by measurement (docs/benchmarks.md).
  double spot_size = kSpotSize;
  /// The sensor's noise, one standard deviation, metres, >= 0 (0: none stated, no margin).
  double noise_sigma = 0;
  double noise_k = 1;  ///< margin = noise_k * noise_sigma, in [0, 10]
  /// Step 2b: close the occupancy by the 3 x 3 x 3 voxel cube. Default on, chosen by measurement
  /// (docs/benchmarks.md, "Ragged surfaces and the slow tail"); false: the single-voxel gaps only.
  bool close_surfaces = true;

  /// Ranges, errors under `prefix` (e.g. "scene.interpretation.noise_sigma: ...").
  Status Validate(const std::string& prefix = "") const;
};

/// min(body_size) + 2 clearance: the narrowest gap the body could pass keeping its clearance.
double LosslessHoleSpan(const RobotModel& robot);
/// spot / 2: a surface point an untextured spot of that diameter hid lies within spot / 2 of the
/// samples at the hole's rim, so a body that keeps c + spot / 2 from them keeps c from it,
/// whatever the surface's shape and the direction of approach (step 5).
double RimMargin(double spot);

/// The interpretation as the collision world applies it: every choice a number. Default: off
/// (CollisionWorld's own contract is the raw occupancy; the planner and the service resolve the
/// request's options with ResolveMapInterpretation).
struct MapInterpretation {
  bool enabled = false;
  int isolated_min_points = 0;
  double isolated_radius = 0;   ///< metres; 0: auto from the measured spacing
  bool close_surfaces = false;  ///< step 2b
  double hole_span = 0;         ///< metres; 0: no hole closing
  double edge_margin = 0;       ///< metres; 0: surface edges not grown
  double rim_margin = 0;        ///< metres added around the rims' boxes; 0: no rims split off
  double line_end_margin = 0;   ///< metres; 0: thin structures' ends not continued
  /// Grown edges (a guess at unseen surface) stay out of these balls (ResolveMapInterpretation:
  /// the start, where the vehicle is, and the goal), so that a guess never refuses a plan that the
  /// measured map allows.
  std::vector<Eigen::Vector3d> keep_clear;
  double keep_clear_radius = 0;  ///< metres (clearance + half the body's diagonal + sqrt(3) margin)
  double margin = 0;             ///< metres added around every cloud box
};

/// The request's options with the robot's lossless span filled in, and grown edges, rims and
/// thin ends kept clear of the body at `keep_clear` (the start and the goal; radius clearance +
/// the body's half diagonal + the noise margin). Options must be valid.
MapInterpretation ResolveMapInterpretation(const MapInterpretationOptions& options,
                                           const RobotModel& robot,
                                           std::vector<Eigen::Vector3d> keep_clear = {});

/// What the map was taken as (proto PlanResponse.map).
struct MapReport {
  bool interpreted = false;               ///< the stage ran (an obstacle cloud and enabled)
  std::size_t points_in = 0;              ///< obstacle cloud points
  std::size_t points_isolated = 0;        ///< of which dropped as isolated
  std::size_t voxels_in = 0;              ///< occupied by the points, before the stage
  std::size_t voxels_isolated = 0;        ///< of which dropped
  std::size_t voxels_single_gaps = 0;     ///< single-voxel gaps closed
  std::size_t voxels_surface_closed = 0;  ///< voxels added closing surfaces (step 2b)
  std::size_t voxels_closed = 0;          ///< voxels added by hole closing
  std::size_t voxels_edges = 0;           ///< voxels added growing surface edges
  std::size_t voxels_rims = 0;            ///< of the voxels out, at a rim (grown by rim_margin)
  std::size_t voxels_line_ends = 0;       ///< voxels added continuing thin structures' ends
  std::size_t voxels_out = 0;             ///< occupied voxels planned against
  double spacing = 0;                     ///< measured point spacing, metres (0: not measured)
  double isolated_radius = 0;             ///< as applied, metres
  int isolated_min_points = 0;            ///< as applied
  double hole_span = 0;                   ///< as applied, metres
  double edge_margin = 0;                 ///< as applied, metres
  double rim_margin = 0;                  ///< as applied, metres (beyond margin)
  double line_end_margin = 0;             ///< as applied, metres
  double margin = 0;                      ///< as applied, metres
};

/// For an error about a cloud box (type kVoxel, from `cloud`): which points of the cloud lie in it
/// (the first few indices and the count) and why they were kept, or that closing added it.
std::string DescribeCloudBox(const PointCloud& cloud, const Obstacle& box, const MapReport& report);

/// Sampled voxels of the spacing estimate (step 1 above).
constexpr std::size_t kSpacingSample = 512;

}  // namespace aquavis

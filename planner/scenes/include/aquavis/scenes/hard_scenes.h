// Harder built-in scenes (issue 10): a seabed under the whole route, pillars and a hull standing
// on it, a ledge overhanging the route, a forest of thin columns, a wall with one gap off the
// straight line, dense clutter of yawed boxes. Each is made of primitives; SurfaceCloudForm turns
// any scene into the form a vehicle's map gives: every primitive's surface sampled on a grid into
// the obstacle cloud. Deterministic. Routes are 16 m along world x from (0, 0, 0).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquavis/scenes/builtin_scenes.h"

namespace aquavis {

/// "seabed_pillars": a 24 x 12 m seabed 1 m below the route; four pillars (radius 0.4 m) standing
/// on it beside the route, feature patches on their faces 0.3-0.9 m above the path.
BuiltinScene SeabedPillarsScene();
/// "seabed_hull": a 9 m hull (2.4 x 2.4 m, deckhouse on top) resting on the seabed 3.4 m left of
/// the route, features along its side and deck edge.
BuiltinScene SeabedHullScene();
/// "ledge": a rock wall 2.4 m left of the route with a ledge overhanging the route from x = 4 to
/// 12, its underside 0.8 m above the path; features under the ledge and on the wall. Rolled, the
/// body is 0.225 m tall, so the roll that sees the features is bounded by the overhang.
BuiltinScene LedgeScene();
/// "column_forest:N": thin columns (radius 0.06 m) from the seabed to 2 m above the path on a
/// jittered 2.4 m lattice across the route, one row on the straight line; features on a third of
/// them.
BuiltinScene ColumnForestScene(std::uint64_t seed);
/// "wall_gap": a wall across the route at x = 8 whose only opening is a 2.4 x 2.4 m gap 3.5 m to
/// the left, 0.5 m up; the seabed below; features around the gap.
BuiltinScene WallGapScene();
/// "dense_clutter:N": 25 yawed boxes (0.3 to 1.2 m) in an 8 x 6 x 3 m region across the route,
/// features on half of them.
BuiltinScene DenseClutterScene(std::uint64_t seed);

/// "occluders:N" (issue 27): six stations along the route, alternately left and right of it at 1.6
/// to 2.4 m, each one of six kinds in a seeded order: an open feature patch on a block; the same
/// covered by a 1 cm plate 0.25 m in front of it; a grate of 4 cm slats 0.3 m in front of one; a
/// patch field on the far face of a 0.2 m wall; a pillar (radius 0.4 m) with features all round;
/// three thin columns before a patch. Features 1 cm off their surfaces, 4 cm apart.
BuiltinScene OccluderScene(std::uint64_t seed);

/// The names above with seed 1 ("column_forest:1", "dense_clutter:1", "occluders:1"), in order.
std::vector<std::string> HardSceneNames();

/// Points every `spacing` metres (at most) on the surface of a primitive (box, sphere, cylinder;
/// meshes: their triangles), world frame.
PointCloud SampleSurface(const Obstacle& obstacle, double spacing);

/// The same scene with every primitive replaced by its surface samples (SampleSurface) in
/// obstacle_cloud, voxelized at `voxel_size`; an existing obstacle cloud is kept (at the new voxel
/// size); features unchanged. Name suffixed ".cloud".
BuiltinScene SurfaceCloudForm(const BuiltinScene& scene, double spacing, double voxel_size);

}  // namespace aquavis

// Point clouds: packed float32 xyz in the world frame, metres (12 bytes a point, the wire layout).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace aquavis {

using PointCloud = std::vector<Eigen::Vector3f>;

/// Index of the first point with a NaN or infinite coordinate, or -1 when all are finite.
long FirstNonFinitePoint(const PointCloud& cloud);

/// The workspace: every position the planner takes (obstacle poses, mesh vertices, cloud points,
/// start, goal, trajectory states, objectives) has |x|, |y|, |z| <= this, metres, and every
/// dimension (box sizes, radii, lengths) is at most this. 100 km is beyond any vehicle's map; the
/// bound keeps FCL's bounding-volume arithmetic finite (a box at y = 1e300 crashed its tree
/// build: found by tests/fuzz/collision_world_fuzz, regression input in its corpus).
constexpr double kMaxCoordinate = 1e5;

/// Index of the first point with a coordinate beyond +-kMaxCoordinate, or -1 (NaN is not beyond:
/// check FirstNonFinitePoint first).
long FirstPointOutsideWorkspace(const PointCloud& cloud);

}  // namespace aquavis

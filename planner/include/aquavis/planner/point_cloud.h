// Point clouds: packed float32 xyz in the world frame, metres (12 bytes a point, the wire layout).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace aquavis {

using PointCloud = std::vector<Eigen::Vector3f>;

/// Index of the first point with a NaN or infinite coordinate, or -1 when all are finite.
long FirstNonFinitePoint(const PointCloud& cloud);

}  // namespace aquavis

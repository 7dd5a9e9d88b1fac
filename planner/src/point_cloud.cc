#include "aquavis/planner/point_cloud.h"

namespace aquavis {

long FirstNonFinitePoint(const PointCloud& cloud) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud[i].allFinite()) return static_cast<long>(i);
  }
  return -1;
}

long FirstPointOutsideWorkspace(const PointCloud& cloud) {
  const auto bound = static_cast<float>(kMaxCoordinate);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud[i].cwiseAbs().maxCoeff() > bound) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace aquavis

#include "aquavis/sim/feature_map.h"

#include <cmath>

namespace aquavis::sim {

void FeatureMap::Add(const PointCloud& scan) {
  for (const Eigen::Vector3f& p : scan) {
    const Key k = KeyOf(p);
    if (!cells_.emplace(k, p).second) continue;
    order_.push_back(k);
    if (order_.size() > max_) {
      cells_.erase(order_.front());
      order_.pop_front();
    }
  }
}

std::vector<Eigen::Vector3f> FeatureMap::Points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(order_.size());
  for (const Key& k : order_) out.push_back(cells_.at(k));
  return out;
}

FeatureMap::Key FeatureMap::KeyOf(const Eigen::Vector3f& p) const {
  return {long(std::floor(p.x() / voxel_)), long(std::floor(p.y() / voxel_)),
          long(std::floor(p.z() / voxel_))};
}

}  // namespace aquavis::sim

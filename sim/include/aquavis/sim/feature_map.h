// The vehicle's bounded map of sensed points: one point per voxel (the first seen), the oldest
// voxels evicted beyond the bound, so a request built from it stays bounded however long the
// mission (the closed loop's feature map; the load tool's replanning scenario).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <unordered_map>
#include <vector>

#include "aquavis/planner/point_cloud.h"

namespace aquavis::sim {

class FeatureMap {
 public:
  /// `voxel`: the voxel edge, metres, > 0; `max_points`: the bound, >= 1.
  FeatureMap(double voxel, std::size_t max_points) : voxel_(voxel), max_(max_points) {}

  /// Adds the points of `scan` whose voxel is new; evicts the oldest voxels beyond the bound.
  void Add(const PointCloud& scan);
  /// The kept points, oldest first.
  std::vector<Eigen::Vector3f> Points() const;
  std::size_t size() const { return order_.size(); }

 private:
  struct Key {
    long x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return std::size_t(k.x) * 73856093u ^ std::size_t(k.y) * 19349663u ^
             std::size_t(k.z) * 83492791u;
    }
  };
  Key KeyOf(const Eigen::Vector3f& p) const;

  double voxel_;
  std::size_t max_;
  std::unordered_map<Key, Eigen::Vector3f, Hash> cells_;
  std::deque<Key> order_;
};

}  // namespace aquavis::sim

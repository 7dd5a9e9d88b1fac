// A point cloud validated once and shared between plans, with the work on it that depends only
// on its points memoized: the voxel occupancy per voxel size (CollisionWorld) and DBSCAN's
// clusters per extraction options (ExtractObjectives). The service keeps these in its map cache
// (server/map_cache.h) so that a replan over an unchanged map skips the transfer, the
// validation, the voxel sort and the clustering; a plan from a PreparedCloud answers exactly what
// the same plan from its points would (each memo is the function the plain path calls, computed
// once; tests/planner/prepared_cloud_test.cc and the service's by-digest test check it).
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "aquavis/planner/point_cloud.h"
#include "aquavis/status/status.h"

namespace aquavis {

class PreparedCloud {
 public:
  /// Checks every point (finite, within +-kMaxCoordinate); errors name `field` with the point's
  /// index, e.g. "scene.obstacle_cloud[17]: coordinates must be finite".
  static StatusOr<std::shared_ptr<const PreparedCloud>> Create(PointCloud points,
                                                               const std::string& field);
  const PointCloud& points() const { return points_; }
  /// The points' bytes plus every memoized value's estimate (its vectors' capacities).
  std::size_t bytes() const;

  /// The value `make` computes, once per `key`: later calls with the key get the same object.
  /// `size` estimates a value's bytes for bytes(). Thread-safe; `make` runs under the lock.
  template <typename T>
  std::shared_ptr<const T> Memo(const std::string& key, const std::function<T()>& make,
                                const std::function<std::size_t(const T&)>& size) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = memo_.find(key);
    if (it != memo_.end()) {
      ++hits_;
      return std::static_pointer_cast<const T>(it->second.value);
    }
    auto value = std::make_shared<const T>(make());
    memo_[key] = {value, size(*value)};
    return value;
  }
  /// Memo() calls answered from the memo (tests: the second plan reuses the first's work).
  std::size_t memo_hits() const;
  /// The memo's keys, in order (for carrying memos over to a changed cloud: cloud_delta.h).
  std::vector<std::string> memo_keys() const;
  /// The memoized value for `key`, or null when none was computed.
  template <typename T>
  std::shared_ptr<const T> Peek(const std::string& key) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = memo_.find(key);
    return it == memo_.end() ? nullptr : std::static_pointer_cast<const T>(it->second.value);
  }
  /// Sets the memo for `key` to a value computed elsewhere, which must equal what Memo()'s
  /// `make` would compute (cloud_delta.h derives it incrementally). Ignored when already set.
  template <typename T>
  void Seed(const std::string& key, std::shared_ptr<const T> value, std::size_t bytes) const {
    std::lock_guard<std::mutex> lock(mu_);
    memo_.emplace(key, Entry{std::move(value), bytes});
  }

 private:
  explicit PreparedCloud(PointCloud points) : points_(std::move(points)) {}
  struct Entry {
    std::shared_ptr<const void> value;
    std::size_t bytes = 0;
  };
  PointCloud points_;
  mutable std::mutex mu_;
  mutable std::map<std::string, Entry> memo_;
  mutable std::size_t hits_ = 0;
};

}  // namespace aquavis

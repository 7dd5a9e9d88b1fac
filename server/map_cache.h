// A solver worker's cache of clouds it was sent with their digests (issue 29: a map sent once).
// Keyed by the SHA-256 of a cloud's xyz bytes (types.proto, Scene); the values are
// PreparedClouds, so a hit also reuses the voxel count and the clusters memoized on them.
//
// Bounded in bytes (PreparedCloud::bytes(): the points and their memos), least recently used
// first out. A cloud larger than the bound is used for its own plan and not kept. The cache never
// changes an answer: a plan from a cached cloud is the plan from the same bytes sent again
// (prepared_cloud.h). One per worker process, used by its one job at a time; not thread-safe.
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "aquavis/planner/prepared_cloud.h"

namespace aquavis::service {

class MapCache {
 public:
  /// `max_bytes` 0: nothing is kept (every reference misses).
  explicit MapCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  /// The cloud for `digest` (32 raw bytes), now the most recently used; null when not held.
  std::shared_ptr<const PreparedCloud> Find(const std::string& digest);
  /// Keeps `cloud` under `digest` (replacing nothing: a digest names one content), then trims.
  void Insert(const std::string& digest, std::shared_ptr<const PreparedCloud> cloud);
  /// Evicts least recently used clouds until the cache is within its bound again (memos grow
  /// after insertion: called after every job).
  void Trim();

  /// Digests inserted and evicted since the last call (the worker's reply tells the front end).
  std::vector<std::string> TakeInserted();
  std::vector<std::string> TakeEvicted();

  std::size_t bytes() const;
  std::size_t size() const { return entries_.size(); }
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  struct Entry {
    std::string digest;
    std::shared_ptr<const PreparedCloud> cloud;
  };
  std::size_t max_bytes_;
  std::list<Entry> lru_;  // front: most recently used
  std::unordered_map<std::string, std::list<Entry>::iterator> entries_;
  std::vector<std::string> inserted_, evicted_;
};

}  // namespace aquavis::service

#include "map_cache.h"

#include <algorithm>

namespace aquavis::service {

std::shared_ptr<const PreparedCloud> MapCache::Find(const std::string& digest) {
  const auto it = entries_.find(digest);
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->cloud;
}

void MapCache::Insert(const std::string& digest, std::shared_ptr<const PreparedCloud> cloud) {
  if (entries_.count(digest) != 0) {
    Find(digest);
    return;
  }
  if (cloud->bytes() > max_bytes_) return;  // used for its plan, never kept
  lru_.push_front({digest, std::move(cloud)});
  entries_[digest] = lru_.begin();
  // A digest evicted and inserted again in one job is held: it is reported inserted only.
  evicted_.erase(std::remove(evicted_.begin(), evicted_.end(), digest), evicted_.end());
  inserted_.push_back(digest);
  Trim();
}

void MapCache::Trim() {
  std::size_t total = bytes();
  while (total > max_bytes_ && !lru_.empty()) {
    const Entry& last = lru_.back();
    total -= last.cloud->bytes();
    const auto was = std::find(inserted_.begin(), inserted_.end(), last.digest);
    if (was != inserted_.end()) {
      inserted_.erase(was);  // never announced: nothing to retract
    } else {
      evicted_.push_back(last.digest);
    }
    entries_.erase(last.digest);
    lru_.pop_back();
  }
}

std::vector<std::string> MapCache::TakeInserted() { return std::exchange(inserted_, {}); }
std::vector<std::string> MapCache::TakeEvicted() { return std::exchange(evicted_, {}); }

std::size_t MapCache::bytes() const {
  std::size_t total = 0;
  for (const Entry& e : lru_) total += e.cloud->bytes();
  return total;
}

}  // namespace aquavis::service

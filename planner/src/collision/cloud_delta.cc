#include "aquavis/planner/cloud_delta.h"

#include <algorithm>
#include <cstdlib>

#include "aquavis/planner/field_checks.h"
#include "collision/voxel_boxes.h"

namespace aquavis {
namespace {

bool Inside(const Eigen::Vector3f& p, const std::vector<Eigen::AlignedBox3d>& boxes) {
  const Eigen::Vector3d q = p.cast<double>();
  for (const Eigen::AlignedBox3d& b : boxes) {
    if (b.contains(q)) return true;
  }
  return false;
}

// base - removed + added, on counted voxel lists in (z, y, x) order; lo and hi from the result
// (the fresh count's range: the range of the distinct voxels).
internal::Occupancy Merge(const internal::Occupancy& base, const internal::Occupancy& removed,
                          const internal::Occupancy& added) {
  internal::Occupancy out;
  out.points = base.points - removed.points + added.points;
  std::size_t r = 0, a = 0;
  const auto emit = [&](const internal::VoxelKey& k, std::uint32_t n) {
    if (n == 0) return;
    out.keys.push_back(k);
    out.counts.push_back(n);
  };
  for (std::size_t b = 0; b < base.keys.size() || a < added.keys.size();) {
    const bool take_added =
        b == base.keys.size() ||
        (a < added.keys.size() && internal::VoxelBefore(added.keys[a], base.keys[b]));
    if (take_added) {
      emit(added.keys[a], added.counts[a]);
      ++a;
      continue;
    }
    std::uint64_t n = base.counts[b];
    if (r < removed.keys.size() && removed.keys[r] == base.keys[b]) n -= removed.counts[r++];
    if (a < added.keys.size() && added.keys[a] == base.keys[b]) n += added.counts[a++];
    emit(base.keys[b], static_cast<std::uint32_t>(std::min<std::uint64_t>(n, UINT32_MAX)));
    ++b;
  }
  for (std::size_t i = 0; i < out.keys.size(); ++i) {
    for (int ax = 0; ax < 3; ++ax) {
      out.lo[ax] = i == 0 ? out.keys[i][ax] : std::min(out.lo[ax], out.keys[i][ax]);
      out.hi[ax] = i == 0 ? out.keys[i][ax] : std::max(out.hi[ax], out.keys[i][ax]);
    }
  }
  return out;
}

}  // namespace

StatusOr<std::shared_ptr<const PreparedCloud>> ApplyChange(const PreparedCloud& base,
                                                           const CloudChange& change,
                                                           const std::string& field) {
  AQUAVIS_RETURN_IF_ERROR(checks::CheckCloud(field + ".added", change.added));
  PointCloud points, gone;
  points.reserve(base.points().size() + change.added.size());
  for (const Eigen::Vector3f& p : base.points()) {
    (Inside(p, change.removed) ? gone : points).push_back(p);
  }
  points.insert(points.end(), change.added.begin(), change.added.end());
  StatusOr<std::shared_ptr<const PreparedCloud>> out =
      PreparedCloud::Create(std::move(points), "scene.obstacle_cloud");
  if (!out.ok()) return out;
  using Counted = StatusOr<internal::Occupancy>;
  for (const std::string& key : base.memo_keys()) {
    if (key.rfind("occupancy ", 0) != 0) continue;  // only counts carry over exactly
    const std::shared_ptr<const Counted> counted = base.Peek<Counted>(key);
    if (!counted || !counted->ok()) continue;
    const double v = std::strtod(key.c_str() + 10, nullptr);  // the key's hex float
    Counted removed = internal::CountVoxels(gone, v),
            added = internal::CountVoxels(change.added, v);
    if (!removed.ok() || !added.ok()) continue;  // the result's own count will say why
    auto merged = std::make_shared<const Counted>(Merge(**counted, *removed, *added));
    const std::size_t bytes = (*merged)->bytes();
    (*out)->Seed<Counted>(key, std::move(merged), bytes);
  }
  return out;
}

}  // namespace aquavis

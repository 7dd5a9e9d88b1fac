#include "aquavis/planner/dbscan.h"

#include <algorithm>
#include <cmath>

#include "dbscan_core.h"
#include "validation.h"

namespace aquavis {
namespace {

inline double Dist2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double dx = double(a.x()) - b.x(), dy = double(a.y()) - b.y(), dz = double(a.z()) - b.z();
  return dx * dx + dy * dy + dz * dz;
}

// Open-addressing hash map from a packed cell key to a dense cell id. Faster than
// std::unordered_map for the millions of inserts and lookups a large cloud needs.
class CellTable {
 public:
  explicit CellTable(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    keys_.assign(cap, kEmpty);
    ids_.assign(cap, 0);
    mask_ = cap - 1;
  }
  // Returns the id for `key`, inserting `next_id` if absent (and reporting it via `inserted`).
  std::uint32_t Insert(std::uint64_t key, std::uint32_t next_id, bool* inserted) {
    std::size_t h = Hash(key) & mask_;
    while (true) {
      if (keys_[h] == key) {
        *inserted = false;
        return ids_[h];
      }
      if (keys_[h] == kEmpty) {
        keys_[h] = key;
        ids_[h] = next_id;
        *inserted = true;
        return next_id;
      }
      h = (h + 1) & mask_;
    }
  }
  // Dense id of `key`, or -1.
  long Find(std::uint64_t key) const {
    std::size_t h = Hash(key) & mask_;
    while (true) {
      if (keys_[h] == key) return ids_[h];
      if (keys_[h] == kEmpty) return -1;
      h = (h + 1) & mask_;
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::size_t Hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
  std::size_t mask_ = 0;
};

constexpr int kBits = 21;  // per axis, so that three coordinates pack into 63 bits
constexpr std::int64_t kMaxCell = (std::int64_t{1} << kBits) - 2;

std::uint64_t Pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (std::uint64_t(x) << (2 * kBits)) | (std::uint64_t(y) << kBits) | std::uint64_t(z);
}

StatusOr<DbscanResult> GridDbscan(const PointCloud& pts, const DbscanParams& params) {
  const std::size_t n = pts.size();
  // Cell edge a hair above eps so that rounding can never put two points within eps more than
  // one cell apart.
  const double cell = params.eps * (1.0 + 1e-9);
  Eigen::Vector3d lo = pts[0].cast<double>();
  for (const auto& p : pts) lo = lo.cwiseMin(p.cast<double>());
  lo -= Eigen::Vector3d::Constant(cell);  // keep every neighbour cell coordinate >= 0

  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c = (pts[i].cast<double>() - lo) / cell;
    if (c.maxCoeff() >= double(kMaxCell)) {
      return Status::InvalidArgument(
          "eps", "too small for the cloud's extent (more than 2^21 grid cells along an axis)");
    }
    key[i] = Pack(std::int64_t(c.x()), std::int64_t(c.y()), std::int64_t(c.z()));
  }

  // Counting sort of the points by cell: dense cell ids, then contiguous ranges.
  CellTable table(std::min<std::size_t>(n, 1u << 24));
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> count;
  for (std::size_t i = 0; i < n; ++i) {
    bool inserted = false;
    const std::uint32_t id = table.Insert(key[i], static_cast<std::uint32_t>(count.size()), &inserted);
    if (inserted) {
      count.push_back(0);
    }
    cell_of[i] = id;
    ++count[id];
  }
  const std::size_t cells = count.size();
  std::vector<std::uint32_t> start(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] = start[c] + count[c];
  std::vector<std::uint32_t> orig(n), fill(start.begin(), start.end() - 1);
  std::vector<std::uint64_t> key_of_cell(cells);
  for (std::size_t i = 0; i < n; ++i) {
    orig[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    key_of_cell[cell_of[i]] = key[i];
  }
  PointCloud sorted(n);
  std::vector<std::uint32_t> cell_at(n);
  for (std::size_t p = 0; p < n; ++p) {
    sorted[p] = pts[orig[p]];
    cell_at[p] = cell_of[orig[p]];
  }

  // The occupied cells among the 27 around each cell.
  std::vector<std::uint32_t> nbr_start(cells + 1, 0), nbr;
  nbr.reserve(cells * 8);
  const std::uint64_t mask = (std::uint64_t{1} << kBits) - 1;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint64_t k = key_of_cell[c];
    const std::int64_t x = std::int64_t(k >> (2 * kBits)), y = std::int64_t((k >> kBits) & mask),
                       z = std::int64_t(k & mask);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const long id = table.Find(Pack(x + dx, y + dy, z + dz));
          if (id >= 0) nbr.push_back(static_cast<std::uint32_t>(id));
        }
    nbr_start[c + 1] = static_cast<std::uint32_t>(nbr.size());
  }

  const double eps2 = params.eps * params.eps;
  auto each = [&](std::size_t i, auto&& f) {
    const Eigen::Vector3f& pi = sorted[i];
    const std::uint32_t c = cell_at[i];
    for (std::uint32_t k = nbr_start[c]; k < nbr_start[c + 1]; ++k) {
      const std::uint32_t nc = nbr[k];
      for (std::uint32_t j = start[nc]; j < start[nc + 1]; ++j) {
        if (Dist2(pi, sorted[j]) <= eps2 && f(j)) return;
      }
    }
  };
  return internal::RunDbscan(n, params.min_points, &orig, each);
}

DbscanResult BruteDbscan(const PointCloud& pts, const DbscanParams& params) {
  const double eps2 = params.eps * params.eps;
  auto each = [&](std::size_t i, auto&& f) {
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (Dist2(pts[i], pts[j]) <= eps2 && f(j)) return;
    }
  };
  return internal::RunDbscan(pts.size(), params.min_points, nullptr, each);
}

}  // namespace

const char* ToString(NeighborIndex index) {
  switch (index) {
    case NeighborIndex::kGrid: return "grid";
    case NeighborIndex::kPclKdTree: return "pcl_kdtree";
    case NeighborIndex::kBruteForce: return "brute_force";
  }
  return "unknown";
}

StatusOr<DbscanResult> Dbscan(const PointCloud& points, const DbscanParams& params,
                              NeighborIndex index) {
  if (!(std::isfinite(params.eps) && params.eps > 0)) {
    return Status::InvalidArgument("eps", "must be finite and > 0, got " + internal::Num(params.eps));
  }
  if (params.min_points < 1) {
    return Status::InvalidArgument("min_points",
                                   "must be >= 1, got " + std::to_string(params.min_points));
  }
  if (const long bad = FirstNonFinitePoint(points); bad >= 0) {
    return Status::InvalidArgument("points[" + std::to_string(bad) + "]",
                                   "coordinates must be finite");
  }
  if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
    return Status::ResourceExhausted("points: more than 2^32 - 1 points");
  }
  if (points.empty()) return DbscanResult{};
  switch (index) {
    case NeighborIndex::kGrid: return GridDbscan(points, params);
    case NeighborIndex::kPclKdTree: return internal::DbscanPclKdTree(points, params);
    case NeighborIndex::kBruteForce: return BruteDbscan(points, params);
  }
  return Status::InvalidArgument("index", "unknown neighbour index");
}

}  // namespace aquavis

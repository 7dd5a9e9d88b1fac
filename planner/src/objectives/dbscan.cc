#include "aquavis/planner/dbscan.h"

#include <algorithm>
#include <cmath>

#include "aquavis/planner/field_checks.h"
#include "objectives/dbscan_core.h"

namespace aquavis {
namespace {

inline double Dist2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double dx = double(a.x()) - b.x(), dy = double(a.y()) - b.y(), dz = double(a.z()) - b.z();
  return dx * dx + dy * dy + dz * dz;
}

// Column visiting order: the point's own column first, where counting queries mostly stop.
constexpr std::size_t kOrder[9] = {4, 1, 3, 5, 7, 0, 2, 6, 8};

// LSD radix sort of (key, index) pairs by key, 11 bits a pass: linear time, stable.
void RadixSort(std::vector<std::uint64_t>* keys, std::vector<std::uint32_t>* idx) {
  const std::size_t n = keys->size();
  std::vector<std::uint64_t> k2(n);
  std::vector<std::uint32_t> i2(n);
  std::uint64_t all = 0;
  for (std::uint64_t k : *keys) all |= k;
  for (int shift = 0; shift < 63 && (all >> shift) != 0; shift += 11) {
    std::size_t count[2049] = {0};
    for (std::uint64_t k : *keys) ++count[((k >> shift) & 2047) + 1];
    for (int b = 0; b < 2048; ++b) count[b + 1] += count[b];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t dst = count[((*keys)[i] >> shift) & 2047]++;
      k2[dst] = (*keys)[i];
      i2[dst] = (*idx)[i];
    }
    keys->swap(k2);
    idx->swap(i2);
  }
}

// Points sorted by cell key (cell edge just over eps). The cells within one step along x and y
// and z of a cell form nine runs of consecutive keys ("columns" along z), hence nine contiguous
// ranges of the sorted points: a query scans memory in order and never touches a hash table.
struct CellGrid {
  PointCloud sorted;                      // the points in key order
  std::vector<std::uint32_t> orig;        // sorted position -> input index
  std::vector<std::uint64_t> cell_key;    // per cell
  std::vector<std::uint32_t> cell_start;  // per cell, then n: a cell's sorted positions
  std::vector<std::uint32_t> cell_at;     // sorted position -> cell
  // Per cell, its nine columns as runs of cells [first, end): 18 numbers.
  std::vector<std::uint32_t> column;
  std::size_t cells() const { return cell_key.size(); }
  const std::uint32_t* columns_of(std::size_t c) const { return &column[c * 18]; }
};

// Sorted keys and cells of the points, or an error when eps is too small for the extent.
StatusOr<CellGrid> SortIntoCells(const PointCloud& pts, double eps, std::uint64_t* sx,
                                 std::uint64_t* sy) {
  const std::size_t n = pts.size();
  // Cell edge a hair above eps so that rounding can never put two points within eps more than
  // one cell apart.
  const double cell = eps * (1.0 + 1e-9);
  Eigen::Vector3d lo = pts[0].cast<double>(), hi = lo;
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  // Two cells of margin on each side, added to the integer cell coordinates (not to `lo`: a cell
  // below the coordinates' rounding step would vanish there, as fuzzing found with eps =
  // 5e-324): every cell coordinate is in [2, extent - 3], so neighbour keys never leave the grid.
  // Compact keys: key = (x * ny + y) * nz + z, so the neighbour at (dx, dy, dz) is a fixed offset
  // and the radix sort needs only as many passes as the key has bits.
  const Eigen::Vector3d ext = ((hi - lo) / cell).array().floor() + 5.0;
  if (!(ext.prod() < 9.0e18)) {
    return Status::InvalidArgument("eps",
                                   "too small for the cloud's extent (more than 9e18 grid cells)");
  }
  const std::uint64_t ny = std::uint64_t(ext.y()), nz = std::uint64_t(ext.z());
  *sx = ny * nz;
  *sy = nz;
  CellGrid g;
  std::vector<std::uint64_t> key(n);
  g.orig.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c = ((pts[i].cast<double>() - lo) / cell).array().floor() + 2.0;
    key[i] = std::uint64_t(c.x()) * *sx + std::uint64_t(c.y()) * *sy + std::uint64_t(c.z());
    g.orig[i] = static_cast<std::uint32_t>(i);
  }
  RadixSort(&key, &g.orig);
  g.sorted.resize(n);
  for (std::size_t p = 0; p < n; ++p) g.sorted[p] = pts[g.orig[p]];
  // Cells: runs of equal keys.
  g.cell_at.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    if (p == 0 || key[p] != key[p - 1]) {
      g.cell_key.push_back(key[p]);
      g.cell_start.push_back(static_cast<std::uint32_t>(p));
    }
    g.cell_at[p] = static_cast<std::uint32_t>(g.cell_key.size() - 1);
  }
  g.cell_start.push_back(static_cast<std::uint32_t>(n));
  return g;
}

// The nine columns of every cell. For a fixed (dx, dy) the column's first key grows with the
// cell key, so one forward-moving pointer per column finds them all in linear time.
void FindColumns(std::uint64_t sx, std::uint64_t sy, CellGrid* g) {
  const std::size_t cells = g->cells();
  g->column.assign(cells * 18, 0);
  std::size_t ptr[9] = {0};
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint64_t k = g->cell_key[c];
    int col = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy, ++col) {
        const std::uint64_t centre =
            k + std::uint64_t(std::int64_t(sx) * dx + std::int64_t(sy) * dy);
        const std::uint64_t first = centre - 1, last = centre + 1;
        std::size_t& q = ptr[col];
        while (q < cells && g->cell_key[q] < first) ++q;
        std::size_t e = q;
        while (e < cells && g->cell_key[e] <= last) ++e;
        g->column[c * 18 + 2 * std::size_t(col)] = static_cast<std::uint32_t>(q);
        g->column[c * 18 + 2 * std::size_t(col) + 1] = static_cast<std::uint32_t>(e);
      }
    }
  }
}

// |a - b| <= eps: float first (no conversions), the exact double test only near the boundary,
// so the neighbourhoods are the same as all-double. The band covers float rounding of coordinate
// differences at the cloud's largest magnitude.
class WithinEps {
 public:
  WithinEps(const PointCloud& pts, double eps) : eps2_(eps * eps) {
    double big = 0;
    for (const auto& p : pts) big = std::max(big, double(p.cwiseAbs().maxCoeff()));
    const double band = 8.0 * eps * big * 1.2e-7 + eps2_ * 1e-5;
    accept_ = float(eps2_ - band);
    reject_ = float(eps2_ + band);
  }
  bool operator()(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
    const float d2 = (a - b).squaredNorm();
    if (d2 < accept_) return true;
    if (d2 > reject_) return false;
    return Dist2(a, b) <= eps2_;
  }

 private:
  double eps2_;
  float accept_, reject_;
};

// Connectivity, cell-aware: once every core point of a cell is known to be in one component
// ("settled"), a query whose component already contains that cell skips the cell entirely.
// Inside clusters nearly every neighbour cell is skipped this way.
void UnionCoreCells(const CellGrid& g, const WithinEps& within,
                    const std::vector<std::uint8_t>& core, internal::UnionFind& uf) {
  const std::size_t cells = g.cells();
  std::vector<std::uint32_t> rep(cells, ~0u);  // first core position of each cell
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::uint32_t j = g.cell_start[c]; j < g.cell_start[c + 1]; ++j) {
      if (core[j]) {
        rep[c] = j;
        break;
      }
    }
  }
  std::vector<std::uint8_t> settled(cells, 0);
  for (std::size_t c = 0; c < cells; ++c) {
    if (rep[c] == ~0u) continue;
    const std::uint32_t* r = g.columns_of(c);
    for (std::uint32_t i = rep[c]; i < g.cell_start[c + 1]; ++i) {
      if (!core[i]) continue;
      std::uint32_t ri = uf.Find(i);
      const Eigen::Vector3f pi = g.sorted[i];
      for (const std::size_t col : kOrder) {
        for (std::uint32_t d = std::max<std::uint32_t>(r[2 * col], std::uint32_t(c));
             d < r[2 * col + 1]; ++d) {
          if (rep[d] == ~0u) continue;
          if (settled[d] && uf.Find(rep[d]) == ri) continue;
          // Scan the cell's later core points; it is settled if all of them end up in ri's
          // component and no earlier core point of it was left out.
          bool all = rep[d] > i || (d == c && rep[d] == i);
          for (std::uint32_t j = std::max(g.cell_start[d], i + 1); j < g.cell_start[d + 1]; ++j) {
            if (!core[j]) continue;
            std::uint32_t rj = uf.Find(j);
            if (rj != ri && within(pi, g.sorted[j])) rj = ri = uf.JoinRoots(ri, rj);
            all = all && rj == ri;
          }
          if (all) settled[d] = 1;
        }
      }
    }
  }
}

StatusOr<DbscanResult> GridDbscan(const PointCloud& pts, const DbscanOptions& params) {
  std::uint64_t sx = 0, sy = 0;
  StatusOr<CellGrid> built = SortIntoCells(pts, params.eps, &sx, &sy);
  if (!built.ok()) return built.status();
  CellGrid& g = *built;
  FindColumns(sx, sy, &g);
  const WithinEps within(pts, params.eps);
  auto each = [&](std::size_t i, std::size_t first, auto&& pre, auto&& f) {
    const Eigen::Vector3f pi = g.sorted[i];
    const std::uint32_t* r = g.columns_of(g.cell_at[i]);
    const auto lo_j = static_cast<std::uint32_t>(first);
    for (const std::size_t col : kOrder) {
      const std::uint32_t a = std::max(g.cell_start[r[2 * col]], lo_j),
                          b = g.cell_start[r[2 * col + 1]];
      for (std::uint32_t j = a; j < b; ++j) {
        if (within(pi, g.sorted[j]) && pre(j) && f(j)) return;
      }
    }
  };
  auto grid_union = [&](std::size_t, const std::vector<std::uint8_t>& core, internal::UnionFind& uf,
                        auto&) { UnionCoreCells(g, within, core, uf); };
  return internal::RunDbscan(pts.size(), params.min_points, &g.orig, each, grid_union);
}

DbscanResult BruteDbscan(const PointCloud& pts, const DbscanOptions& params) {
  const double eps2 = params.eps * params.eps;
  auto each = [&](std::size_t i, std::size_t first, auto&& pre, auto&& f) {
    for (std::size_t j = first; j < pts.size(); ++j) {
      if (pre(j) && Dist2(pts[i], pts[j]) <= eps2 && f(j)) return;
    }
  };
  return internal::RunDbscan(pts.size(), params.min_points, nullptr, each);
}

}  // namespace

const char* ToString(NeighborIndex index) {
  switch (index) {
    case NeighborIndex::kGrid:
      return "grid";
    case NeighborIndex::kPclKdTree:
      return "pcl_kdtree";
    case NeighborIndex::kBruteForce:
      return "brute_force";
  }
  return "unknown";
}

Status DbscanOptions::Validate(const std::string& prefix) const {
  AQUAVIS_RETURN_IF_ERROR(checks::CheckPositive(prefix + "eps", eps));
  if (min_points < 1) {
    return Status::InvalidArgument(prefix + "min_points",
                                   "must be >= 1, got " + std::to_string(min_points));
  }
  return Status::Ok();
}

StatusOr<DbscanResult> Dbscan(const PointCloud& points, const DbscanOptions& params,
                              NeighborIndex index) {
  AQUAVIS_RETURN_IF_ERROR(params.Validate());
  if (const long bad = FirstNonFinitePoint(points); bad >= 0) {
    return Status::InvalidArgument("points[" + std::to_string(bad) + "]",
                                   "coordinates must be finite");
  }
  return internal::DbscanOnCheckedPoints(points, params, index);
}

StatusOr<DbscanResult> internal::DbscanOnCheckedPoints(const PointCloud& points,
                                                       const DbscanOptions& params,
                                                       NeighborIndex index) {
  if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
    return Status::ResourceExhausted("points: more than 2^32 - 1 points");
  }
  if (points.empty()) return DbscanResult{};
  switch (index) {
    case NeighborIndex::kGrid:
      return GridDbscan(points, params);
    case NeighborIndex::kPclKdTree:
      return internal::DbscanPclKdTree(points, params);
    case NeighborIndex::kBruteForce:
      return BruteDbscan(points, params);
  }
  return Status::InvalidArgument("index", "unknown neighbour index");
}

}  // namespace aquavis

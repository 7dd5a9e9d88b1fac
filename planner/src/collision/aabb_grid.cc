#include "collision/aabb_grid.h"

#include <algorithm>
#include <cmath>

namespace aquavis::internal {

AabbGrid::AabbGrid(const std::vector<Eigen::Vector3d>& lo, const std::vector<Eigen::Vector3d>& hi)
    : lo_box_(lo), hi_box_(hi) {
  if (lo.empty()) return;
  Eigen::Vector3d a = lo.front(), b = hi.front();
  for (std::size_t i = 0; i < lo.size(); ++i) {
    a = a.cwiseMin(lo[i]);
    b = b.cwiseMax(hi[i]);
  }
  origin_ = a;
  top_ = b;
  const Eigen::Vector3d ext = b - a;
  // About kCellsPerObject cells an object (a few boxes a cell on a voxel map; a handful of
  // primitives get a coarse grid, cheap to build), never more than kMaxCells.
  const double cells = std::min(double(kMaxCells), kCellsPerObject * double(lo.size()));
  cell_ = std::max(kMinCell, std::cbrt(ext.prod() / cells));
  // The +1 per axis can overshoot the bound on flat or thin scenes: widen until it holds.
  for (;;) {
    const Eigen::Vector3d n = (ext / cell_).array().floor() + 1.0;
    if (n.prod() <= double(kMaxCells)) {
      dims_ = n.cast<int>();
      break;
    }
    cell_ *= 1.25;
  }
  // Two passes (counts, then entries): compressed rows, one per cell.
  std::vector<Eigen::Vector3i> c0(lo.size()), c1(lo.size());
  cells_.assign(std::size_t(dims_.prod()) + 1, 0);
  for (std::size_t i = 0; i < lo.size(); ++i) {
    c0[i] = Clamp(Floor(lo[i]));
    c1[i] = Clamp(Floor(hi[i]));
    const Eigen::Vector3i n = c1[i] - c0[i] + Eigen::Vector3i::Ones();
    if (std::int64_t(n.x()) * n.y() * n.z() > kMaxCellsPerObject) {
      big_.push_back(std::uint32_t(i));
      c1[i].x() = c0[i].x() - 1;  // binned nowhere
      continue;
    }
    for (int z = c0[i].z(); z <= c1[i].z(); ++z) {
      for (int y = c0[i].y(); y <= c1[i].y(); ++y) {
        for (int x = c0[i].x(); x <= c1[i].x(); ++x) {
          ++cells_[std::size_t((std::int64_t(z) * dims_.y() + y) * dims_.x() + x) + 1];
        }
      }
    }
  }
  first_ = c0;
  for (std::size_t c = 1; c < cells_.size(); ++c) cells_[c] += cells_[c - 1];
  entries_.resize(cells_.back());
  std::vector<std::uint32_t> fill(cells_.begin(), cells_.end() - 1);
  for (std::size_t i = 0; i < lo.size(); ++i) {
    for (int z = c0[i].z(); z <= c1[i].z(); ++z) {
      for (int y = c0[i].y(); y <= c1[i].y(); ++y) {
        for (int x = c0[i].x(); x <= c1[i].x(); ++x) {
          entries_[fill[std::size_t((std::int64_t(z) * dims_.y() + y) * dims_.x() + x)]++] =
              std::uint32_t(i);
        }
      }
    }
  }
}

Eigen::Vector3i AabbGrid::Floor(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor((p[k] - origin_[k]) / cell_);
    // Far outside the grid (a query beyond the scene): any value past the edge clamps the same.
    c[k] = f < -1 ? -1 : (f > dims_[k] ? dims_[k] : int(f));
  }
  return c;
}

}  // namespace aquavis::internal

// A static broadphase for the collision world's candidate queries (internal): the objects' axis-
// aligned bounding boxes binned into a uniform grid, queried with a box. Replaces FCL's dynamic
// AABB tree for the optimizer's queries: on a noisy sensor map of ~20,000 small cloud boxes the
// tree's traversal and its per-query probe object were over a third of a plan's time
// (docs/benchmarks.md, "The candidate broadphase").
//
// Contract: ForEachOverlap(lo, hi, f) calls f(i) exactly once for every object i whose box
// [min_i, max_i] meets the closed query box [lo, hi] (min_i <= hi and lo <= max_i on every axis),
// and for no other; the order is unspecified. Each object is binned into the cells its box
// covers; one that would cover more than kMaxCellsPerObject cells is kept on a list tested at
// every query instead. A pair is reported only from the cell holding the overlap's minimum corner
// max(min_i, lo), which lies in both boxes' cell ranges, so no per-query marks are needed and
// concurrent queries are safe. Cells are cubes of edge max(kMinCell, the edge that gives the
// objects' bounds about kCellsPerObject cells per object, at most kMaxCells).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace aquavis::internal {

class AabbGrid {
 public:
  /// metres; chosen side by side against 0.5 and 1.0 on noisy maps (docs/benchmarks.md)
  static constexpr double kMinCell = 0.3;
  static constexpr std::int64_t kMaxCells = 1 << 21;       ///< grid cells at most
  static constexpr std::int64_t kMaxCellsPerObject = 512;  ///< larger objects: the list
  static constexpr double kCellsPerObject = 16;            ///< the grid's size, about

  AabbGrid() = default;
  /// `lo[i]`, `hi[i]`: object i's box (finite, lo <= hi).
  AabbGrid(const std::vector<Eigen::Vector3d>& lo, const std::vector<Eigen::Vector3d>& hi);

  template <typename F>
  void ForEachOverlap(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) const {
    if ((lo.array() <= origin_.array()).all() && (hi.array() >= top_.array()).all()) {
      for (std::size_t i = 0; i < lo_box_.size(); ++i) f(i);  // a query over everything
      return;
    }
    for (const std::uint32_t i : big_) {
      if (Meets(i, lo, hi)) f(std::size_t(i));
    }
    if (cells_.empty()) return;
    const Eigen::Vector3i c0 = Clamp(Floor(lo)), c1 = Clamp(Floor(hi));
    for (int z = c0.z(); z <= c1.z(); ++z) {
      for (int y = c0.y(); y <= c1.y(); ++y) {
        for (int x = c0.x(); x <= c1.x(); ++x) {
          const std::int64_t c = (std::int64_t(z) * dims_.y() + y) * dims_.x() + x;
          for (std::uint32_t k = cells_[std::size_t(c)]; k < cells_[std::size_t(c) + 1]; ++k) {
            const std::uint32_t i = entries_[k];
            // Only from the cell of the overlap's minimum corner: floor and the clamp are
            // monotonic, so its cell is the larger of the two boxes' first cells, per axis.
            const Eigen::Vector3i& o = first_[i];
            if (std::max(o.x(), c0.x()) != x || std::max(o.y(), c0.y()) != y ||
                std::max(o.z(), c0.z()) != z) {
              continue;
            }
            if (Meets(i, lo, hi)) f(std::size_t(i));
          }
        }
      }
    }
  }

  std::size_t big_objects() const { return big_.size(); }
  double cell() const { return cell_; }

 private:
  bool Meets(std::uint32_t i, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
    return (lo_box_[i].array() <= hi.array()).all() && (lo.array() <= hi_box_[i].array()).all();
  }
  Eigen::Vector3i Floor(const Eigen::Vector3d& p) const;
  Eigen::Vector3i Clamp(const Eigen::Vector3i& c) const {
    return c.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  }

  std::vector<Eigen::Vector3d> lo_box_, hi_box_;
  std::vector<Eigen::Vector3i> first_;  ///< each object's first cell (its box's minimum corner)
  std::vector<std::uint32_t> big_;
  std::vector<std::uint32_t> cells_;                  ///< CSR offsets, one more than the cells
  std::vector<std::uint32_t> entries_;                ///< object indices, cell by cell
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  ///< the objects' bounds: min
  Eigen::Vector3d top_ = Eigen::Vector3d::Zero();     ///< and max
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  double cell_ = kMinCell;
};

}  // namespace aquavis::internal

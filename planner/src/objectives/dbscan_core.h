// The DBSCAN algorithm, written once against an abstract neighbour enumerator so that every
// neighbour index (grid, PCL kd-tree, brute force) runs the same labelling code.
#pragma once

#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "aquavis/planner/dbscan.h"

namespace aquavis::internal {

/// Dbscan for points and options already checked (finite points, DbscanOptions::Validate): a
/// validated request's feature cloud is not scanned again (ValidatedPlanRequest).
StatusOr<DbscanResult> DbscanOnCheckedPoints(const PointCloud& points, const DbscanOptions& params,
                                             NeighborIndex index);

/// Union-find over point positions with path halving; the root is the smallest position.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t Find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  /// Joins the sets of roots `a` and `b`; returns the new root.
  std::uint32_t JoinRoots(std::uint32_t a, std::uint32_t b) {
    if (a == b) return a;
    if (a < b) {
      parent_[b] = a;
      return a;
    }
    parent_[a] = b;
    return b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

/// The generic connectivity pass: every pair (i < j) of core points within eps is joined, the
/// distance test skipped for pairs already connected.
struct GenericUnionPass {
  template <typename ForEachNeighbor>
  void operator()(std::size_t n, const std::vector<std::uint8_t>& core, UnionFind& uf,
                  ForEachNeighbor& each) const {
    for (std::size_t i = 0; i < n; ++i) {
      if (!core[i]) continue;
      std::uint32_t ri = uf.Find(static_cast<std::uint32_t>(i));
      each(
          i, i + 1,
          [&](std::size_t j) { return core[j] && uf.Find(static_cast<std::uint32_t>(j)) != ri; },
          [&](std::size_t j) {
            ri = uf.JoinRoots(ri, uf.Find(static_cast<std::uint32_t>(j)));
            return false;
          });
    }
  }
};

/// `each(i, first, pre, f)` calls f(j) for every point j >= first with pre(j) true and
/// |p_i - p_j| <= eps (i itself included), in any order, and stops early when f returns true.
/// Within a pass `each` is called with increasing i. Points are addressed by "position" 0..n-1;
/// `orig[pos]` is the caller's index of that point (nullptr: identity). `union_pass` joins the
/// core points into clusters (GenericUnionPass, or a faster index-specific one). Results are in
/// original index order.
template <typename ForEachNeighbor, typename UnionPass = GenericUnionPass>
DbscanResult RunDbscan(std::size_t n, int min_points, const std::vector<std::uint32_t>* orig,
                       ForEachNeighbor&& each, UnionPass&& union_pass = {}) {
  auto original = [orig](std::size_t pos) -> std::size_t { return orig ? (*orig)[pos] : pos; };
  std::vector<std::uint8_t> core(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int count = 0;
    each(
        i, 0, [](std::size_t) { return true; }, [&](std::size_t) { return ++count >= min_points; });
    core[i] = count >= min_points;
  }

  // Clusters = connected components of core points.
  UnionFind uf(n);
  union_pass(n, core, uf, each);

  // Border points join the cluster of their lowest-original-index core neighbour.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> anchor(n, kNone);  // position of the core point deciding the cluster
  for (std::size_t i = 0; i < n; ++i) {
    if (core[i]) {
      anchor[i] = static_cast<std::uint32_t>(i);
      continue;
    }
    std::size_t best = kNone;
    each(
        i, 0,
        [&](std::size_t j) { return core[j] && (best == kNone || original(j) < original(best)); },
        [&](std::size_t j) {
          best = j;
          return false;
        });
    anchor[i] = static_cast<std::uint32_t>(best);
  }

  // Number clusters in order of their lowest original point index.
  DbscanResult r;
  r.labels.assign(n, -1);
  r.core.assign(n, 0);
  std::vector<std::size_t> pos_of(n);
  for (std::size_t p = 0; p < n; ++p) pos_of[original(p)] = p;
  std::vector<int> label_of_root(n, -1);
  for (std::size_t o = 0; o < n; ++o) {
    const std::size_t p = pos_of[o];
    r.core[o] = core[p];
    if (anchor[p] == kNone) continue;
    const std::uint32_t root = uf.Find(anchor[p]);
    if (label_of_root[root] < 0) label_of_root[root] = r.num_clusters++;
    r.labels[o] = label_of_root[root];
  }
  return r;
}

/// PCL KdTreeFLANN backend (pcl_backend.cc). Inputs already validated.
DbscanResult DbscanPclKdTree(const PointCloud& points, const DbscanOptions& params);

}  // namespace aquavis::internal

// The DBSCAN algorithm, written once against an abstract neighbour enumerator so that every
// neighbour index (grid, PCL kd-tree, brute force) runs the same labelling code.
#pragma once

#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "aquavis/planner/dbscan.h"

namespace aquavis::internal {

/// `each(i, pre, f)` calls f(j) for every point j with pre(j) true and |p_i - p_j| <= eps (i itself
/// included) and stops early when f returns true. `pre` is a cheap filter applied before the
/// distance test, which is where the time goes. Points are addressed by "position" 0..n-1; `orig[pos]` is the
/// caller's index of that point (nullptr: identity). Results are in original index order.
template <typename ForEachNeighbor>
DbscanResult RunDbscan(std::size_t n, int min_points, const std::vector<std::uint32_t>* orig,
                       ForEachNeighbor&& each) {
  auto original = [orig](std::size_t pos) -> std::size_t { return orig ? (*orig)[pos] : pos; };
  std::vector<std::uint8_t> core(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int count = 0;
    each(i, [](std::size_t) { return true; }, [&](std::size_t) { return ++count >= min_points; });
    core[i] = count >= min_points;
  }

  // Clusters = connected components of core points (union-find with path halving).
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&parent](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!core[i]) continue;
    // Each pair once (j > i), and only pairs not yet connected need the distance test: inside a
    // dense cluster almost every candidate is skipped by the union-find check.
    const auto ui = static_cast<std::uint32_t>(i);
    each(
        i,
        [&](std::size_t j) {
          return j > i && core[j] && find(ui) != find(static_cast<std::uint32_t>(j));
        },
        [&](std::size_t j) {
          const std::uint32_t a = find(ui), b = find(static_cast<std::uint32_t>(j));
          if (a != b) parent[a < b ? b : a] = a < b ? a : b;
          return false;
        });
  }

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
        i, [&](std::size_t j) { return core[j] && (best == kNone || original(j) < original(best)); },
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
    const std::uint32_t root = find(anchor[p]);
    if (label_of_root[root] < 0) label_of_root[root] = r.num_clusters++;
    r.labels[o] = label_of_root[root];
  }
  return r;
}

/// PCL KdTreeFLANN backend (pcl_backend.cc). Inputs already validated.
DbscanResult DbscanPclKdTree(const PointCloud& points, const DbscanParams& params);

}  // namespace aquavis::internal

#include "aquavis/planner/rrt_connect.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "aquavis/planner/rng.h"

namespace aquavis {
namespace {

struct Tree {
  std::vector<Eigen::Vector3d> node;
  std::vector<int> parent;
  int Nearest(const Eigen::Vector3d& q) const {
    int best = 0;
    double bd = (node[0] - q).squaredNorm();
    for (int i = 1; i < static_cast<int>(node.size()); ++i) {
      const double d = (node[i] - q).squaredNorm();
      if (d < bd) bd = d, best = i;
    }
    return best;
  }
};

// The sampling boxes (RrtOptions::bounds_margin): [0] start, goal and the primitives' centres,
// [1] that with every obstacle's extent (cloud boxes included). A route round a wall or through
// a door lies within [1] however far it is from the line (a cloud's door 3.5 m beside the line
// was out of reach of [0]); [0] holds the first half of the samples, where most paths are, so
// that a path [0] finds is found as soon as before.
std::array<Eigen::AlignedBox3d, 2> SamplingBoxes(const CollisionWorld& world,
                                                 const Eigen::Vector3d& start,
                                                 const Eigen::Vector3d& goal, double margin) {
  Eigen::AlignedBox3d near(start.cwiseMin(goal), start.cwiseMax(goal));
  for (const Obstacle& o : world.obstacles()) {
    if (o.type != ShapeType::kVoxel) near.extend(o.pose.translation());
  }
  Eigen::AlignedBox3d whole = near;
  if (const Eigen::AlignedBox3d all = world.bounds(); !all.isEmpty()) whole.extend(all);
  const Eigen::Vector3d m = Eigen::Vector3d::Constant(margin);
  return {Eigen::AlignedBox3d(near.min() - m, near.max() + m),
          Eigen::AlignedBox3d(whole.min() - m, whole.max() + m)};
}

}  // namespace

std::optional<std::vector<Eigen::Vector3d>> RrtConnect(
    const CollisionWorld& world, const Eigen::Vector3d& body_size, double clearance,
    const Eigen::Vector3d& start, const Eigen::Vector3d& goal, const RrtOptions& options,
    std::uint64_t seed, const StopCondition& stop) {
  DistanceQuery q;
  q.reach = clearance;
  auto edge_ok = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d d = b - a;
    if (d.norm() < 1e-9) return true;
    const Eigen::Quaterniond r = FacingAlong(d);
    const DistanceResult res = world.SweptDistance(body_size, Pose(a, r), Pose(b, r), q);
    return res.empty() || res.min_distance() >= clearance;
  };
  if (edge_ok(start, goal)) return std::vector<Eigen::Vector3d>{start, goal};

  const std::array<Eigen::AlignedBox3d, 2> boxes =
      SamplingBoxes(world, start, goal, options.bounds_margin);
  Rng rng(seed);
  Tree ta{{start}, {-1}}, tb{{goal}, {-1}};
  Tree* a = &ta;
  Tree* b = &tb;
  // Extend `t` from its nearest node towards `target` by at most one step; returns the new node
  // index or -1 when the edge is blocked.
  auto extend = [&](Tree& t, const Eigen::Vector3d& target) {
    const int near = t.Nearest(target);
    Eigen::Vector3d d = target - t.node[near];
    const double len = d.norm();
    if (len < 1e-9) return near;  // already there: no zero-length edge
    const Eigen::Vector3d next =
        len > options.step ? t.node[near] + d * (options.step / len) : target;
    if (!edge_ok(t.node[near], next)) return -1;
    t.node.push_back(next);
    t.parent.push_back(near);
    return static_cast<int>(t.node.size()) - 1;
  };
  for (int it = 0; it < options.max_samples; ++it) {
    if ((it & 15) == 0 && stop.ShouldStop()) return std::nullopt;
    const Eigen::AlignedBox3d& in = boxes[it >= options.max_samples / 2 ? it & 1 : 0];
    const Eigen::Vector3d sample(rng.Uniform(in.min().x(), in.max().x()),
                                 rng.Uniform(in.min().y(), in.max().y()),
                                 rng.Uniform(in.min().z(), in.max().z()));
    const int added = extend(*a, sample);
    if (added >= 0) {
      // Connect: grow the other tree towards the new node until it is reached or blocked.
      const Eigen::Vector3d target = a->node[added];
      int last = -1;
      while (true) {
        last = extend(*b, target);
        if (last < 0) break;
        if ((b->node[last] - target).norm() < 1e-9) break;
      }
      if (last >= 0) {
        std::vector<Eigen::Vector3d> pa, pb;
        for (int i = added; i >= 0; i = a->parent[i]) pa.push_back(a->node[i]);
        for (int i = last; i >= 0; i = b->parent[i]) pb.push_back(b->node[i]);
        std::reverse(pa.begin(), pa.end());
        std::vector<Eigen::Vector3d> path = pa;
        path.insert(path.end(), pb.begin() + 1, pb.end());
        if (a != &ta) std::reverse(path.begin(), path.end());
        // Shortcut smoothing.
        for (int s = 0; s < options.shortcut_attempts && path.size() > 2; ++s) {
          const int n = static_cast<int>(path.size());
          int i = static_cast<int>(rng.Uniform(0, n - 1));
          int j = static_cast<int>(rng.Uniform(0, n - 1));
          if (i > j) std::swap(i, j);
          if (j - i < 2) continue;
          if (edge_ok(path[i], path[j])) path.erase(path.begin() + i + 1, path.begin() + j);
        }
        return path;
      }
    }
    std::swap(a, b);
  }
  return std::nullopt;
}

}  // namespace aquavis

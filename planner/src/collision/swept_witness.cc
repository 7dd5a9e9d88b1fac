#include "collision/swept_witness.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "collision/fcl_shapes.h"

namespace aquavis::internal {

using fcl::CollisionObjectd;

QueryVolume BodyVolume(const Eigen::Vector3d& size, const Pose& pose) {
  QueryVolume q;
  q.body_size = size;
  q.a = q.b = pose;
  q.object = std::make_unique<CollisionObjectd>(
      std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), ToFcl(pose.ToIsometry()));
  return q;
}

QueryVolume SweptVolume(const Eigen::Vector3d& size, const Pose& a, const Pose& b) {
  QueryVolume q;
  q.swept = true;
  q.body_size = size;
  q.a = a;
  q.b = b;
  // The hull of the 16 corners; FCL's GJK needs only the support mapping (a linear scan over
  // the vertices below its edge-walking threshold of 32), so no face list is built.
  auto verts = std::make_shared<std::vector<Eigen::Vector3d>>();
  verts->reserve(16);
  for (const auto& c : BoxCorners(size)) {
    verts->push_back(a.ToWorld(c));
    verts->push_back(b.ToWorld(c));
  }
  auto faces = std::make_shared<std::vector<int>>();
  q.object = std::make_unique<CollisionObjectd>(
      std::make_shared<fcl::Convexd>(verts, 0, faces, false), fcl::Transform3d::Identity());
  return q;
}

namespace {

// Writes the hull's witness as a convex combination of hull vertices lying on the supporting plane
// (the plane through the witness with the contact normal): alpha is the weight on the first pose's
// corners, witness_a / witness_b the weighted points on each body. With at most three vertices
// the decomposition is unique; faces of two translated boxes (parallel edges) give a unique alpha
// as well. Falls back to the nearest support points when no decomposition fits (numerical noise).
// Not exact, penetration (the witness is not on the hull's surface) or numerical noise: the body
// that reaches deeper along the normal owns the gradient; near a tie (both reach the plane within
// kTie) the share blends into the witness's position between the two support points.
void SplitBySupports(const QueryVolume& q, ObstacleDistance* d) {
  constexpr double kTie = 1e-3;
  const Eigen::Vector3d& n = d->normal;
  const Eigen::Vector3d& w = d->point_on_robot;
  const Eigen::Vector3d sa = BoxSupport(q.body_size, q.a, -n),
                        sb = BoxSupport(q.body_size, q.b, -n);
  const double da = n.dot(sa), db = n.dot(sb);
  const Eigen::Vector3d ab = sa - sb;
  const double between =
      ab.squaredNorm() > 1e-18 ? std::clamp((w - sb).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.5;
  const double t = std::min(1.0, std::abs(da - db) / kTie);
  d->alpha = t * (da < db ? 1.0 : 0.0) + (1 - t) * between;
  d->witness_a = sa;
  d->witness_b = sb;
}

}  // namespace

void SplitSweptWitness(const QueryVolume& q, bool exact, ObstacleDistance* d) {
  if (!exact || d->distance <= 0) {
    SplitBySupports(q, d);
    return;
  }
  std::array<Eigen::Vector3d, 16> v;
  const auto corners = BoxCorners(q.body_size);
  for (int i = 0; i < 8; ++i) {
    v[i] = q.a.ToWorld(corners[i]);
    v[8 + i] = q.b.ToWorld(corners[i]);
  }
  const Eigen::Vector3d& w = d->point_on_robot;
  const Eigen::Vector3d& n = d->normal;
  const double h = n.dot(w);
  const double scale = 1.0 + q.body_size.norm();
  std::vector<int> on;
  for (int i = 0; i < 16; ++i) {
    if (n.dot(v[i]) - h < 1e-6 * scale) on.push_back(i);
  }
  // Smallest subset (1, 2 or 3 vertices) whose convex hull contains w.
  auto try_set = [&](const std::vector<int>& idx, Eigen::Vector3d* lambda) -> bool {
    const int k = static_cast<int>(idx.size());
    Eigen::Vector3d lam = Eigen::Vector3d::Zero();
    if (k == 1) {
      if ((v[idx[0]] - w).norm() > 1e-6 * scale) return false;
      lam[0] = 1;
    } else {
      Eigen::Matrix<double, 3, Eigen::Dynamic> e(3, k - 1);
      for (int j = 1; j < k; ++j) e.col(j - 1) = v[idx[j]] - v[idx[0]];
      const Eigen::VectorXd c = e.colPivHouseholderQr().solve(w - v[idx[0]]);
      if ((e * c - (w - v[idx[0]])).norm() > 1e-6 * scale) return false;
      for (int j = 1; j < k; ++j) lam[j] = c[j - 1];
      lam[0] = 1 - c.sum();
      for (int j = 0; j < k; ++j) {
        if (lam[j] < -1e-9) return false;
      }
    }
    *lambda = lam;
    return true;
  };
  const int m = static_cast<int>(on.size());
  std::vector<int> best;
  Eigen::Vector3d lam;
  for (int size = 1; size <= 3 && best.empty(); ++size) {
    for (int i = 0; i < m && best.empty(); ++i) {
      for (int j = (size > 1 ? i + 1 : m); (size > 1 ? j < m : j == m) && best.empty(); ++j) {
        for (int k = (size > 2 ? j + 1 : m); (size > 2 ? k < m : k == m) && best.empty(); ++k) {
          std::vector<int> idx = {on[i]};
          if (size > 1) idx.push_back(on[j]);
          if (size > 2) idx.push_back(on[k]);
          if (try_set(idx, &lam)) best = idx;
        }
      }
    }
  }
  if (best.empty()) {
    SplitBySupports(q, d);
    return;
  }
  double alpha = 0;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < best.size(); ++j) {
    const double l = std::max(0.0, lam[j]);
    if (best[j] < 8) {
      alpha += l;
      pa += l * v[best[j]];
    } else {
      pb += l * v[best[j]];
    }
  }
  alpha = std::clamp(alpha, 0.0, 1.0);
  d->alpha = alpha;
  d->witness_a = alpha > 1e-12 ? Eigen::Vector3d(pa / alpha) : BoxSupport(q.body_size, q.a, -n);
  d->witness_b =
      alpha < 1 - 1e-12 ? Eigen::Vector3d(pb / (1 - alpha)) : BoxSupport(q.body_size, q.b, -n);
}

// A certificate for a separated pair: the gap between the query volume and the obstacle along
// the unit direction `n` (obstacle towards robot), min over the volume of n.x minus max over the
// obstacle of n.y. Any direction gives a lower bound on the distance; along the true witness
// direction it equals the distance. Meshes come as single-triangle pieces.
double GapAlong(const QueryVolume& q, const Obstacle& o, const Eigen::Vector3d& n) {
  double robot = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : BoxCorners(q.body_size)) {
    robot = std::min(robot, n.dot(q.a.ToWorld(c)));
    if (q.swept) robot = std::min(robot, n.dot(q.b.ToWorld(c)));
  }
  const Eigen::Vector3d t = o.pose.translation();
  const Eigen::Matrix3d r = o.pose.linear();
  double obstacle = 0;
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      obstacle = n.dot(t);
      for (int i = 0; i < 3; ++i) obstacle += 0.5 * o.size[i] * std::abs(n.dot(r.col(i)));
      break;
    case ShapeType::kSphere:
      obstacle = n.dot(t) + o.radius;
      break;
    case ShapeType::kCylinder: {
      const double along = n.dot(r.col(2));
      obstacle = n.dot(t) + 0.5 * o.length * std::abs(along) +
                 o.radius * std::sqrt(std::max(0.0, 1.0 - along * along));
      break;
    }
    case ShapeType::kMesh: {  // a piece: one triangle
      obstacle = -std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& v : o.vertices) obstacle = std::max(obstacle, n.dot(o.pose * v));
      break;
    }
  }
  return robot - obstacle;
}

}  // namespace aquavis::internal

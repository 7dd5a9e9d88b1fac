#include "convex_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace aquavis::property {
namespace {

constexpr double kTolerance = 1e-7;  // metres between the bounds on return
constexpr int kMaxIterations = 500;

// Closest point to the origin of the convex hull of `pts` (1 to 4 points), by trying every face
// (every non-empty subset): the closest point of a face's affine hull counts when its barycentric
// coordinates are all >= 0, and the nearest such point over all faces is the hull's. Keeps in
// `pts` only the face it came from. Returns false when the origin is inside a tetrahedron.
double PointScale(const std::vector<Eigen::Vector3d>& s) {
  double m = 0;
  for (const Eigen::Vector3d& p : s) m = std::max(m, p.squaredNorm());
  return m;
}

bool ClosestOnHull(std::vector<Eigen::Vector3d>* pts, Eigen::Vector3d* closest) {
  const int n = static_cast<int>(pts->size());
  double best = std::numeric_limits<double>::infinity();
  int best_mask = 0;
  Eigen::Vector3d best_x = Eigen::Vector3d::Zero();
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<Eigen::Vector3d> s;
    for (int i = 0; i < n; ++i) {
      if (mask & (1 << i)) s.push_back((*pts)[i]);
    }
    const int k = static_cast<int>(s.size()) - 1;
    Eigen::VectorXd lambda(k + 1);
    if (k == 0) {
      lambda(0) = 1;
    } else {
      Eigen::MatrixXd e(3, k);
      for (int i = 0; i < k; ++i) e.col(i) = s[i + 1] - s[0];
      const Eigen::MatrixXd g = e.transpose() * e;
      // Degenerate faces (collinear or coplanar points) are covered by their sub-faces.
      if (std::abs(g.determinant()) < 1e-18 * std::pow(std::max(1.0, g.trace()), k)) continue;
      const Eigen::VectorXd mu = g.ldlt().solve(-e.transpose() * s[0]);
      lambda(0) = 1 - mu.sum();
      lambda.tail(k) = mu;
    }
    if (lambda.minCoeff() < -1e-12) continue;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int i = 0; i <= k; ++i) x += lambda(i) * s[i];
    // The origin's barycentric coordinates: inside the tetrahedron, if they reproduce it. A nearly
    // flat tetrahedron (a 24 m seabed's support points beside a small body) passes the
    // determinant test yet its least-squares coordinates can all be >= 0 for an origin far off
    // its plane: that was read as "inside" (distance 0) before this check.
    if (k == 3) {
      if (x.norm() <= 1e-9 * std::max(1.0, std::sqrt(PointScale(s)))) return false;
      continue;
    }
    if (x.squaredNorm() < best) {
      best = x.squaredNorm();
      best_mask = mask;
      best_x = x;
    }
  }
  std::vector<Eigen::Vector3d> kept;
  for (int i = 0; i < n; ++i) {
    if (best_mask & (1 << i)) kept.push_back((*pts)[i]);
  }
  *pts = std::move(kept);
  *closest = best_x;
  return true;
}

}  // namespace

Convex Convex::Box(const Eigen::Vector3d& centre, const Eigen::Matrix3d& rotation,
                   const Eigen::Vector3d& full_size) {
  Convex c;
  c.kind = Kind::kBox;
  c.centre = centre;
  c.rotation = rotation;
  c.half = full_size / 2;
  return c;
}

Convex Convex::Sphere(const Eigen::Vector3d& centre, double radius) {
  Convex c;
  c.kind = Kind::kSphere;
  c.centre = centre;
  c.radius = radius;
  return c;
}

Convex Convex::Cylinder(const Eigen::Vector3d& centre, const Eigen::Matrix3d& rotation,
                        double radius, double length) {
  Convex c;
  c.kind = Kind::kCylinder;
  c.centre = centre;
  c.rotation = rotation;
  c.radius = radius;
  c.half_length = length / 2;
  return c;
}

Convex Convex::Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  Convex t;
  t.kind = Kind::kTriangle;
  t.vertices = {a, b, c};
  t.centre = (a + b + c) / 3;
  return t;
}

Eigen::Vector3d Convex::Support(const Eigen::Vector3d& d) const {
  switch (kind) {
    case Kind::kBox: {
      const Eigen::Vector3d local = rotation.transpose() * d;
      Eigen::Vector3d corner;
      for (int i = 0; i < 3; ++i) corner[i] = local[i] >= 0 ? half[i] : -half[i];
      return centre + rotation * corner;
    }
    case Kind::kSphere: {
      const double n = d.norm();
      return n > 0 ? Eigen::Vector3d(centre + radius * d / n) : centre;
    }
    case Kind::kCylinder: {
      // In the cylinder's frame, so that the radial part is exactly perpendicular to the axis: a
      // direction almost along the axis leaves a world-frame remainder of rounding noise, partly
      // axial, which would put the "support point" outside the cylinder.
      const Eigen::Vector3d local = rotation.transpose() * d;
      Eigen::Vector3d p(0, 0, local.z() >= 0 ? half_length : -half_length);
      const double n = std::hypot(local.x(), local.y());
      if (n > 1e-12 * local.norm()) {
        p.x() = radius * local.x() / n;
        p.y() = radius * local.y() / n;
      }
      return centre + rotation * p;
    }
    case Kind::kTriangle:
    default: {
      int best = 0;
      for (int i = 1; i < 3; ++i) {
        if (vertices[i].dot(d) > vertices[best].dot(d)) best = i;
      }
      return vertices[best];
    }
  }
}

double Convex::BoundingRadius() const {
  switch (kind) {
    case Kind::kBox:
      return half.norm();
    case Kind::kSphere:
      return radius;
    case Kind::kCylinder:
      return std::hypot(radius, half_length);
    case Kind::kTriangle:
    default: {
      double r = 0;
      for (const Eigen::Vector3d& v : vertices) r = std::max(r, (v - centre).norm());
      return r;
    }
  }
}

DistanceBounds ConvexDistance(const Convex& a, const Convex& b) {
  // GJK on the Minkowski difference D = A - B: dist(A, B) = min |x| over x in D. `v` is the
  // nearest point to the origin of the current simplex (in D: an upper bound); the support point
  // w of D along -v gives the lower bound v.w / |v| (all of D lies beyond that plane).
  const auto support = [&](const Eigen::Vector3d& d) -> Eigen::Vector3d {
    return a.Support(d) - b.Support(-d);  // evaluated: an Eigen expression would dangle
  };
  Eigen::Vector3d v = a.centre - b.centre;
  std::vector<Eigen::Vector3d> simplex;
  double lower = 0;
  for (int it = 0; it < kMaxIterations; ++it) {
    const double vn = v.norm();
    if (vn < 1e-12) return {0, 0};
    const Eigen::Vector3d w = support(-v);
    lower = std::max(lower, v.dot(w) / vn);
    if (vn - lower <= kTolerance) return {std::max(0.0, lower), vn};
    for (const Eigen::Vector3d& p : simplex) {
      if ((p - w).squaredNorm() < 1e-24) return {std::max(0.0, lower), vn};  // no progress
    }
    simplex.push_back(w);
    if (!ClosestOnHull(&simplex, &v)) return {0, 0};
  }
  return {std::max(0.0, lower), v.norm()};
}

}  // namespace aquavis::property

#include "ray_caster.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace aquavis::property {
namespace {

using V = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The first t in [0, 1] at which a + t (b - a) enters the axis-aligned box of half sizes h
// centred at the origin, or +inf. Slabs.
double EntryBox(const V& a, const V& b, const V& h) {
  double t0 = 0, t1 = 1;
  const V d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(a[k]) > h[k]) return kInf;
      continue;
    }
    double u = (-h[k] - a[k]) / d[k], w = (h[k] - a[k]) / d[k];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
    if (t0 > t1) return kInf;
  }
  return t0;
}

// The same for the ball of radius r at the origin: the quadric |a + t d|^2 = r^2.
double EntrySphere(const V& a, const V& b, double r) {
  const V d = b - a;
  const double A = d.squaredNorm(), B = 2 * a.dot(d), C = a.squaredNorm() - r * r;
  if (C <= 0) return 0;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return kInf;
  const double t = (-B - std::sqrt(disc)) / (2 * A);
  return t >= 0 && t <= 1 ? t : kInf;
}

// The same for the cylinder of radius r along z, |z| <= half: a slab and an infinite cylinder.
double EntryCylinder(const V& a, const V& b, double r, double half) {
  const V d = b - a;
  double t0 = 0, t1 = 1;
  if (std::abs(d.z()) < 1e-15) {
    if (std::abs(a.z()) > half) return kInf;
  } else {
    double u = (-half - a.z()) / d.z(), w = (half - a.z()) / d.z();
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
  }
  const double A = d.x() * d.x() + d.y() * d.y();
  const double B = 2 * (a.x() * d.x() + a.y() * d.y());
  const double C = a.x() * a.x() + a.y() * a.y() - r * r;
  if (A < 1e-15) {
    if (C > 0) return kInf;
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return kInf;
    t0 = std::max(t0, (-B - std::sqrt(disc)) / (2 * A));
    t1 = std::min(t1, (-B + std::sqrt(disc)) / (2 * A));
  }
  return t0 <= t1 ? t0 : kInf;
}

double Entry(const Obstacle& o, const V& eye, const V& end) {
  const Eigen::Isometry3d inv = o.pose.inverse();
  const V a = inv * eye, b = inv * end;
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      return EntryBox(a, b, 0.5 * o.size);
    case ShapeType::kSphere:
      return EntrySphere(a, b, o.radius);
    case ShapeType::kCylinder:
      return EntryCylinder(a, b, o.radius, 0.5 * o.length);
    case ShapeType::kMesh:
      break;
  }
  std::fprintf(stderr, "ray_caster: meshes are not supported\n");
  std::abort();
}

}  // namespace

VoxelSet Voxelize(const PointCloud& cloud, double voxel) {
  VoxelSet out;
  for (const Eigen::Vector3f& f : cloud) {
    out.insert({long(std::floor(double(f.x()) / voxel)), long(std::floor(double(f.y()) / voxel)),
                long(std::floor(double(f.z()) / voxel))});
  }
  return out;
}

bool CasterSightFree(const std::vector<Obstacle>& prims, const VoxelSet& voxels, double voxel,
                     const V& eye, const V& p, double tol, const V& normal) {
  const double len = (p - eye).norm();
  // Walking back from p, the height over its tangent plane grows by sin(angle) a metre.
  double untested = tol;
  if (normal.norm() > 0.5 && len > 0) {
    const double height_per_metre = std::abs(normal.dot(eye - p)) / (normal.norm() * len);
    untested = tol / std::max(height_per_metre, std::sin(15.0 * 3.14159265358979323846 / 180));
  }
  if (len <= untested) return true;
  const V end = eye + (p - eye) * ((len - untested) / len);
  for (const Obstacle& o : prims) {
    if (std::isfinite(Entry(o, eye, end))) return false;
  }
  for (const auto& k : voxels) {
    const V c = V(double(k[0]), double(k[1]), double(k[2])) * voxel + V::Constant(0.5 * voxel);
    if (std::isfinite(EntryBox(eye - c, end - c, V::Constant(0.5 * voxel)))) return false;
  }
  return true;
}

bool CasterSees(const std::vector<Obstacle>& prims, const VoxelSet& voxels, double voxel,
                const Eigen::Isometry3d& cam, const V& p, double tol, const CasterFrustum& f,
                const V& normal) {
  const V q = cam.inverse() * p;
  const double range = q.norm();
  if (q.x() <= 0 || range > f.max_range || range < f.min_range) return false;
  if (std::abs(std::atan2(q.y(), q.x())) > 0.5 * f.hfov ||
      std::abs(std::atan2(q.z(), q.x())) > 0.5 * f.vfov) {
    return false;
  }
  return CasterSightFree(prims, voxels, voxel, cam.translation(), p, tol, normal);
}

double CasterM(const std::vector<Obstacle>& prims, const std::vector<CasterCamera>& cameras,
               const std::vector<Pose>& states, const std::vector<std::vector<V>>& objectives,
               double tol) {
  if (states.empty()) return 0;
  long seeing = 0;
  for (const Pose& s : states) {
    Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
    body.linear() = s.orientation.normalized().toRotationMatrix();
    body.translation() = s.position;
    bool any = false;
    for (const CasterCamera& c : cameras) {
      for (const std::vector<V>& points : objectives) {
        for (const V& p : points) {
          if (CasterSees(prims, {}, 0, body * c.extrinsic, p, tol, c.frustum)) {
            any = true;
            break;
          }
        }
        if (any) break;
      }
      if (any) break;
    }
    seeing += any ? 1 : 0;
  }
  return double(seeing) / double(states.size());
}

}  // namespace aquavis::property

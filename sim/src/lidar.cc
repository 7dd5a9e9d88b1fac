#include "aquavis/sim/lidar.h"

#include <cmath>
#include <limits>
#include <utility>

namespace aquavis::sim {
namespace {

constexpr double kNoHit = -1.0;

// Slab method in the box's frame.
double RayBox(const Eigen::Vector3d& half, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = -std::numeric_limits<double>::infinity(),
         t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > half[a]) return kNoHit;
      continue;
    }
    double ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kNoHit;
  }
  if (t1 < 0) return kNoHit;
  return t0 >= 0 ? t0 : 0.0;  // a ray starting inside hits at once
}

double RaySphere(double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r, disc = b * b - c;
  if (disc < 0) return kNoHit;
  const double s = std::sqrt(disc);
  if (-b + s < 0) return kNoHit;
  return -b - s >= 0 ? -b - s : 0.0;
}

// Finite cylinder along z, centred: side (quadratic in x, y) and the two caps.
double RayCylinder(double r, double len, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  const double h = 0.5 * len;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      for (double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
        if (t >= 0 && std::abs(o.z() + t * d.z()) <= h) best = std::min(best, t);
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double z : {-h, h}) {
      const double t = (z - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (t >= 0 && p.x() * p.x() + p.y() * p.y() <= r * r) best = std::min(best, t);
    }
  }
  if (o.x() * o.x() + o.y() * o.y() <= r * r && std::abs(o.z()) <= h) return 0.0;  // inside
  return std::isfinite(best) ? best : kNoHit;
}

// Nearest triangle hit (Moller-Trumbore), both faces.
double RayMesh(const Obstacle& m, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-14) continue;  // parallel to the triangle
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(p) * inv;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0 || u + v > 1) continue;
    const double dist = e2.dot(q) * inv;
    if (dist >= 0) best = std::min(best, dist);
  }
  return std::isfinite(best) ? best : kNoHit;
}

}  // namespace

double RayHit(const Obstacle& o, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  const Eigen::Isometry3d inv = o.pose.inverse();
  const Eigen::Vector3d lo = inv * origin, ld = inv.linear() * dir;
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      return RayBox(0.5 * o.size, lo, ld);
    case ShapeType::kSphere:
      return RaySphere(o.radius, lo, ld);
    case ShapeType::kCylinder:
      return RayCylinder(o.radius, o.length, lo, ld);
    case ShapeType::kMesh:
      return RayMesh(o, lo, ld);
  }
  return kNoHit;
}

Lidar::Lidar(LidarOptions options) : options_(std::move(options)) {
  const int nh = options_.horizontal_rays, nv = options_.vertical_rays;
  for (int v = 0; v < nv; ++v) {
    const double el = nv == 1 ? 0 : options_.vfov * (0.5 - double(v) / (nv - 1));
    for (int h = 0; h < nh; ++h) {
      const double az = nh == 1 ? 0 : options_.hfov * (0.5 - double(h) / (nh - 1));
      // Azimuth about z, elevation towards +z (the camera frustum of robot_model.h).
      directions_.push_back(
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)));
    }
  }
}

namespace {

// The first hit of the ray (origin, d) within `range`: the obstacle's index, or -1 for a miss.
int FirstHit(const SimScene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& d,
             double range, double* t_hit) {
  double best = range;
  int hit = -1;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const double t = RayHit(scene.obstacles[i], origin, d);
    if (t >= 0 && t <= best) best = t, hit = static_cast<int>(i);
  }
  *t_hit = best;
  return hit;
}

// Casts every ray of `directions` (sensor frame) from `sensor` and calls on_hit(obstacle index,
// world point) for each first hit within `range`.
template <typename OnHit>
void CastRays(const SimScene& scene, const Eigen::Isometry3d& sensor,
              const std::vector<Eigen::Vector3d>& directions, double range, OnHit on_hit) {
  const Eigen::Vector3d origin = sensor.translation();
  for (const Eigen::Vector3d& d_sensor : directions) {
    const Eigen::Vector3d d = sensor.linear() * d_sensor;
    double t = 0;
    const int hit = FirstHit(scene, origin, d, range, &t);
    if (hit >= 0) on_hit(static_cast<std::size_t>(hit), Eigen::Vector3d(origin + t * d));
  }
}

}  // namespace

PointCloud Lidar::Scan(const SimScene& scene, const Pose& body) const {
  PointCloud out;
  CastRays(scene, body.ToIsometry() * options_.mount, directions_, options_.range,
           [&](std::size_t hit, const Eigen::Vector3d& p) {
             const Eigen::Vector3d local = scene.obstacles[hit].pose.inverse() * p;
             for (const FeatureRegion& f : scene.features) {
               if (f.obstacle == hit && f.box.exteriorDistance(local) < 1e-9) {
                 out.push_back(p.cast<float>());
                 return;
               }
             }
           });
  return out;
}

PointCloud Lidar::ScanSurfaces(const SimScene& scene, const Pose& body) const {
  PointCloud out;
  CastRays(scene, body.ToIsometry() * options_.mount, directions_, options_.range,
           [&](std::size_t, const Eigen::Vector3d& p) { out.push_back(p.cast<float>()); });
  return out;
}

PointCloud Lidar::ScanFree(const SimScene& scene, const Pose& body, double step, int stride) const {
  PointCloud out;
  const Eigen::Isometry3d sensor = body.ToIsometry() * options_.mount;
  const Eigen::Vector3d origin = sensor.translation();
  const int columns = options_.horizontal_rays;
  for (std::size_t i = 0; i < directions_.size(); ++i) {
    const int row = int(i) / columns, column = int(i) % columns;
    if (row % stride != 0 || column % stride != 0) continue;
    const Eigen::Vector3d d = sensor.linear() * directions_[i];
    double t_hit = 0;
    FirstHit(scene, origin, d, options_.range, &t_hit);
    // Samples at (k + 1/2) step, k counted (no accumulated rounding), short of the hit by step / 2.
    for (int k = 0; (k + 1) * step < t_hit; ++k) {
      out.push_back((origin + (k + 0.5) * step * d).cast<float>());
    }
  }
  return out;
}

}  // namespace aquavis::sim

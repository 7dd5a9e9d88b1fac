#include "collision/segment_tests.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace aquavis::internal {
bool SegmentMeetsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double u = (lo[k] - a[k]) / d[k], w = (hi[k] - a[k]) / d[k];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
    if (t0 > t1) return false;
  }
  return true;
}

bool SegmentMeetsSphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp(-a.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d).squaredNorm() <= r * r;
}

bool SegmentMeetsCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                          double half) {
  const Eigen::Vector3d d = b - a;
  double t0 = 0, t1 = 1;
  if (std::abs(d.z()) < 1e-15) {
    if (std::abs(a.z()) > half) return false;
  } else {
    double u = (-half - a.z()) / d.z(), w = (half - a.z()) / d.z();
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
  }
  const double qa = d.head<2>().squaredNorm(), qb = a.head<2>().dot(d.head<2>());
  const double qc = a.head<2>().squaredNorm() - r * r;
  if (qa < 1e-30) return qc <= 0 && t0 <= t1;
  const double disc = qb * qb - qa * qc;  // the roots of qa t^2 + 2 qb t + qc
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  t0 = std::max(t0, (-qb - s) / qa);
  t1 = std::min(t1, (-qb + s) / qa);
  return t0 <= t1;
}

bool SegmentMeetsTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const std::vector<Eigen::Vector3d>& v) {
  const Eigen::Vector3d d = b - a, e1 = v[1] - v[0], e2 = v[2] - v[0];
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return false;  // parallel: a sight line along a plane sees past it
  const Eigen::Vector3d s = a - v[0];
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double w = d.dot(q) / det;
  if (w < 0 || u + w > 1) return false;
  const double t = e2.dot(q) / det;
  return t >= 0 && t <= 1;
}

}  // namespace aquavis::internal

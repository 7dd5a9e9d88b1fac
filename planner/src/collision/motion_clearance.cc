#include "aquavis/planner/motion_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aquavis {
namespace {
// Enough pieces for any rotation up to pi with a 0.5 m body at 1e-4 m; beyond it the bound of the
// last piece is simply subtracted (still a valid lower bound).
constexpr int kMaxPieces = 256;

// Largest distance of a corner of the box (half extents h) from the axis `u` (unit) through its
// centre: sqrt(|h|^2 - min over corners (c . u)^2).
double MaxCornerRadius(const Eigen::Vector3d& h, const Eigen::Vector3d& u) {
  double min_along = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 4; ++s) {  // the other four corners are the negatives of these
    const Eigen::Vector3d c(h.x(), (s & 1) ? h.y() : -h.y(), (s & 2) ? h.z() : -h.z());
    min_along = std::min(min_along, std::abs(c.dot(u)));
  }
  return std::sqrt(std::max(0.0, h.squaredNorm() - min_along * min_along));
}
}  // namespace

Pose InterpolateMotion(const Pose& a, const Pose& b, double t) {
  return Pose((1 - t) * a.position + t * b.position,
              a.orientation.normalized().slerp(t, b.orientation.normalized()).normalized());
}

double RotationAngle(const Pose& a, const Pose& b) {
  return a.orientation.normalized().angularDistance(b.orientation.normalized());
}

double RotationSweepBound(const Eigen::Vector3d& body_size, const Pose& a, const Pose& b) {
  const Eigen::AngleAxisd rel(a.orientation.normalized().conjugate() * b.orientation.normalized());
  const double theta = std::min(M_PI, std::abs(rel.angle()));
  if (theta < 1e-12) return 0.0;
  return MaxCornerRadius(0.5 * body_size, rel.axis().normalized()) * (1.0 - std::cos(0.5 * theta));
}

double MotionClearance(const CollisionWorld& world, const Eigen::Vector3d& body_size, const Pose& a,
                       const Pose& b, double reach, double tolerance) {
  const double delta = RotationSweepBound(body_size, a, b);
  int pieces = 1;
  while (pieces < kMaxPieces &&
         RotationSweepBound(body_size, a, InterpolateMotion(a, b, 1.0 / pieces)) > tolerance) {
    ++pieces;
  }
  double lo = std::numeric_limits<double>::infinity();
  Pose from = a;
  for (int j = 1; j <= pieces; ++j) {
    const Pose to = j == pieces ? b : InterpolateMotion(a, b, double(j) / pieces);
    const double dj = pieces == 1 ? delta : RotationSweepBound(body_size, from, to);
    DistanceQuery q;
    q.reach = reach + dj;
    const DistanceResult r = world.SweptDistance(body_size, from, to, q);
    if (!r.empty()) lo = std::min(lo, r.min_distance() - dj);
    from = to;
  }
  return lo;
}

}  // namespace aquavis

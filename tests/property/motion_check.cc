#include "motion_check.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace aquavis::property {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The exact obstacles as convex pieces: primitives, mesh triangles, occupied voxels.
std::vector<Convex> Pieces(const Scene& scene) {
  std::vector<Convex> out;
  for (const Obstacle& o : scene.obstacles) {
    const Vector3d c = o.pose.translation();
    const Matrix3d r = o.pose.linear();
    switch (o.type) {
      case ShapeType::kBox:
        out.push_back(Convex::Box(c, r, o.size));
        break;
      case ShapeType::kSphere:
        out.push_back(Convex::Sphere(c, o.radius));
        break;
      case ShapeType::kCylinder:
        out.push_back(Convex::Cylinder(c, r, o.radius, o.length));
        break;
      default:
        for (const Eigen::Vector3i& t : o.triangles) {
          out.push_back(Convex::Triangle(o.pose * o.vertices[t[0]], o.pose * o.vertices[t[1]],
                                         o.pose * o.vertices[t[2]]));
        }
    }
  }
  std::set<std::tuple<long, long, long>> voxels;
  const double v = scene.voxel_size;
  for (const Eigen::Vector3f& p : scene.obstacle_cloud) {
    voxels.emplace(static_cast<long>(std::floor(p.x() / v)),
                   static_cast<long>(std::floor(p.y() / v)),
                   static_cast<long>(std::floor(p.z() / v)));
  }
  for (const auto& [i, j, k] : voxels) {
    out.push_back(Convex::Box(Vector3d((i + 0.5) * v, (j + 0.5) * v, (k + 0.5) * v),
                              Matrix3d::Identity(), Vector3d::Constant(v)));
  }
  return out;
}

MotionCheck CheckMotion(const std::vector<Pose>& traj, const Vector3d& body, double required,
                        const std::vector<Convex>& pieces, double step) {
  MotionCheck c;
  c.min_clearance = INFINITY;
  const double body_r = body.norm() / 2;
  for (std::size_t k = 0; k + 1 < traj.size(); ++k) {
    const Pose& a = traj[k];
    const Pose& b = traj[k + 1];
    const double angle = a.orientation.angularDistance(b.orientation);
    const double travel = (b.position - a.position).norm() + body_r * angle;
    const int m = std::max(1, static_cast<int>(std::ceil(travel / step)));
    for (int s = 0; s <= m; ++s) {
      const double t = static_cast<double>(s) / m;
      const Vector3d p = (1 - t) * a.position + t * b.position;
      const Matrix3d r = a.orientation.slerp(t, b.orientation).toRotationMatrix();
      const Convex box = Convex::Box(p, r, body);
      ++c.samples;
      for (const Convex& o : pieces) {
        // Far pieces cannot matter: centre distance minus both bounding radii is a lower bound.
        const double far = (o.centre - p).norm() - body_r - o.BoundingRadius();
        if (far > required + 0.05 && far > c.min_clearance) continue;
        const auto d = ConvexDistance(box, o);
        if (d.upper < c.min_clearance) {
          c.worst_pose = Pose(p, a.orientation.slerp(t, b.orientation));
          c.worst_piece = static_cast<std::size_t>(&o - pieces.data());
          c.worst_segment = k;
        }
        c.min_clearance = std::min(c.min_clearance, d.upper);
        if (d.upper < required) c.violated = true;
      }
    }
  }
  return c;
}

}  // namespace aquavis::property

#include "aquavis/planner/warm_starts.h"

#include <algorithm>
#include <cmath>

namespace aquavis {

Trajectory StraightLine(const Pose& start, const Eigen::Vector3d& goal, int n) {
  Trajectory t;
  const Eigen::Vector3d d = goal - start.position;
  const Eigen::Quaterniond facing = FacingAlong(d);
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? double(i) / double(n - 1) : 0.0;
    t.push_back(Pose(start.position + s * d, facing));
  }
  return t;
}

Trajectory ResamplePath(const std::vector<Eigen::Vector3d>& path, const Pose& start, int n) {
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    cum[i] = cum[i - 1] + (path[i] - path[i - 1]).norm();
  std::vector<Eigen::Vector3d> p(n);
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = cum.back() * double(k) / double(n - 1);
    while (seg + 2 < path.size() && cum[seg + 1] < s) ++seg;
    const double l = cum[seg + 1] - cum[seg];
    const double t = l > 1e-12 ? std::clamp((s - cum[seg]) / l, 0.0, 1.0) : 0.0;
    p[k] = path[seg] + t * (path[seg + 1] - path[seg]);
  }
  p.front() = path.front();
  p.back() = path.back();
  Trajectory traj(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d d = k + 1 < n ? p[k + 1] - p[k] : p[k] - p[k - 1];
    traj[k] = Pose(p[k], d.norm() > 1e-9 ? FacingAlong(d) : start.orientation);
  }
  traj.front() = start;
  return traj;
}

Trajectory StraightWarmStart(const Pose& start, const Eigen::Vector3d& goal, int n) {
  Trajectory t = StraightLine(start, goal, n);
  t.front() = start;
  return t;
}

std::vector<WarmStart> DetourWarmStarts(const Pose& start, const Eigen::Vector3d& goal,
                                        double amplitude, int n) {
  const Eigen::Vector3d dir = (goal - start.position).normalized();
  Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(dir);
  if (left.norm() < 1e-6) left = Eigen::Vector3d::UnitY();  // vertical travel
  left.normalize();
  const Eigen::Vector3d up = dir.cross(left).normalized();
  auto detour = [&](const Eigen::Vector3d& offset) {
    std::vector<Eigen::Vector3d> p(n);
    for (int k = 0; k < n; ++k) {
      const double s = double(k) / double(n - 1);
      p[k] = start.position + s * (goal - start.position) + amplitude * std::sin(M_PI * s) * offset;
    }
    return ResamplePath(p, start, n);
  };
  return {{"detour_left", detour(left)},
          {"detour_right", detour(-left)},
          {"detour_up", detour(up)},
          {"detour_down", detour(-up)}};
}

}  // namespace aquavis

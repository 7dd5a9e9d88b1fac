#include "optimization/trajectory_states.h"

#include <Eigen/Geometry>

#include "so3.h"

namespace aquavis::internal {

Pose TrajectoryStates::PoseOf(int i) const {
  return Pose(p[i], Eigen::Quaterniond(r[i]).normalized());
}

TrajectoryStates DecodeStates(const VariableLayout& layout, const double* x, const Pose& start,
                              const Eigen::Vector3d& goal,
                              const std::vector<Eigen::Matrix3d>& r_ref) {
  const int n = layout.n;
  TrajectoryStates s;
  s.p.resize(n);
  s.r.resize(n);
  s.jr.assign(n, Eigen::Matrix3d::Identity());
  for (int i = 0; i < n; ++i) {
    if (i == 0) {
      s.p[i] = start.position;
    } else if (i == n - 1) {
      s.p[i] = goal;
    } else {
      const int j = layout.Position(i);
      s.p[i] = Eigen::Vector3d(x[j], x[j + 1], x[j + 2]);
    }
    if (i == 0) {
      s.r[i] = start.orientation.normalized().toRotationMatrix();
    } else {
      const int j = layout.Rotation(i);
      const Eigen::Vector3d wi(x[j], x[j + 1], x[j + 2]);
      s.r[i] = r_ref[i] * Exp(wi);
      s.jr[i] = RightJacobian(wi);
    }
  }
  return s;
}

}  // namespace aquavis::internal

// Randomized scenes shared by the planner tests (deterministic seeds).
#pragma once

#include <random>

#include "aquavis/planner/pose.h"
#include "aquavis/planner/scene.h"

namespace aquavis::testing {

inline Eigen::Isometry3d RandomPose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent), a(-3.14159, 3.14159);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(a(rng), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(a(rng) / 2, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(a(rng), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return t;
}

inline Pose RandomRobotPose(std::mt19937& rng, double extent) {
  return Pose::FromIsometry(RandomPose(rng, extent));
}

/// A tetrahedron mesh of edge ~`s`.
inline Obstacle Tetra(const Eigen::Isometry3d& pose, double s) {
  return Obstacle::Mesh(pose,
                        {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(s, 0, 0),
                         Eigen::Vector3d(0, s, 0), Eigen::Vector3d(0, 0, s)},
                        {Eigen::Vector3i(0, 2, 1), Eigen::Vector3i(0, 1, 3),
                         Eigen::Vector3i(0, 3, 2), Eigen::Vector3i(1, 2, 3)});
}

/// Mixed primitives plus an obstacle cloud, within a cube of half-size `extent`.
inline Scene RandomScene(unsigned seed, int primitives, int cloud_points, double extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> size(0.1, 0.8), u(-extent, extent);
  Scene s;
  for (int i = 0; i < primitives; ++i) {
    const Eigen::Isometry3d pose = RandomPose(rng, extent);
    switch (i % 4) {
      case 0:
        s.obstacles.push_back(
            Obstacle::Box(pose, Eigen::Vector3d(size(rng), size(rng), size(rng))));
        break;
      case 1:
        s.obstacles.push_back(Obstacle::Sphere(pose.translation(), size(rng) / 2));
        break;
      case 2:
        s.obstacles.push_back(Obstacle::Cylinder(pose, size(rng) / 2, size(rng)));
        break;
      default:
        s.obstacles.push_back(Tetra(pose, size(rng)));
        break;
    }
  }
  s.voxel_size = 0.2;
  for (int i = 0; i < cloud_points; ++i) {
    s.obstacle_cloud.emplace_back(float(u(rng)), float(u(rng)), float(u(rng)));
  }
  return s;
}

}  // namespace aquavis::testing

// Obstacle primitives. All dimensions in metres; poses are shape -> world.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "aquavis/status/status.h"

namespace aquavis {

enum class ShapeType {
  kBox,       ///< `size` = full extents along the shape's x, y, z
  kSphere,    ///< `radius`
  kCylinder,  ///< `radius`, `length` along the shape's z axis, centred on the origin
  /// Triangle mesh `vertices` (shape frame) and `triangles` (vertex indices). A surface: a body
  /// entirely inside a closed mesh touches no triangle and is not in collision. Use primitives
  /// for solid volumes.
  kMesh,
  kVoxel,  ///< axis-aligned box of occupied voxels from an obstacle cloud, extents `size`
};

/// "box", "sphere", "cylinder", "mesh", "voxel".
const char* ToString(ShapeType type);

struct Obstacle {
  ShapeType type = ShapeType::kBox;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double radius = 0.5;
  double length = 1.0;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  static Obstacle Box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size);
  static Obstacle Sphere(const Eigen::Vector3d& centre, double radius);
  static Obstacle Cylinder(const Eigen::Isometry3d& pose, double radius, double length);
  static Obstacle Mesh(const Eigen::Isometry3d& pose, std::vector<Eigen::Vector3d> vertices,
                       std::vector<Eigen::Vector3i> triangles);

  /// Checks dimensions, finiteness, rotation orthonormality and triangle indices; the error names
  /// the field under `prefix` (e.g. "scene.obstacles[3].radius: must be > 0, got -1").
  Status Validate(const std::string& prefix) const;
};

}  // namespace aquavis

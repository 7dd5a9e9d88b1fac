// An independent distance routine for the randomized safety property (safety_property.cc): the
// Euclidean distance between two convex shapes by GJK (Gilbert, Johnson and Keerthi, 1988) on
// their support functions, written here without FCL or any planner code, so that it can judge
// what the planner's CollisionWorld reports.
//
// Shapes: boxes (any orientation), spheres, cylinders (any axis), triangles. The result brackets
// the distance: lower <= d <= upper, upper - lower <= 1e-7 m on return (0 and 0 when the shapes
// touch or overlap; no penetration depth).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace aquavis::property {

struct Convex {
  enum class Kind { kBox, kSphere, kCylinder, kTriangle };
  Kind kind = Kind::kBox;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< shape -> world (box, cylinder)
  Eigen::Vector3d half = Eigen::Vector3d::Ones();          ///< box half extents
  double radius = 0;                                       ///< sphere, cylinder
  double half_length = 0;                                  ///< cylinder, along its local z
  std::array<Eigen::Vector3d, 3> vertices{};               ///< triangle, world frame

  static Convex Box(const Eigen::Vector3d& centre, const Eigen::Matrix3d& rotation,
                    const Eigen::Vector3d& full_size);
  static Convex Sphere(const Eigen::Vector3d& centre, double radius);
  static Convex Cylinder(const Eigen::Vector3d& centre, const Eigen::Matrix3d& rotation,
                         double radius, double length);
  static Convex Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c);

  /// The shape's point farthest along `d` (any non-zero direction).
  Eigen::Vector3d Support(const Eigen::Vector3d& d) const;
  /// A radius about `centre` that contains the shape.
  double BoundingRadius() const;
};

struct DistanceBounds {
  double lower = 0;
  double upper = 0;
};

DistanceBounds ConvexDistance(const Convex& a, const Convex& b);

}  // namespace aquavis::property

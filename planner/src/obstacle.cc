#include "aquavis/planner/obstacle.h"

#include <algorithm>

#include "aquavis/planner/field_checks.h"

namespace aquavis {

const char* ToString(ShapeType type) {
  switch (type) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kSphere:
      return "sphere";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kMesh:
      return "mesh";
    case ShapeType::kVoxel:
      return "voxel";
  }
  return "unknown";
}

Obstacle Obstacle::Box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size) {
  Obstacle o;
  o.type = ShapeType::kBox;
  o.pose = pose;
  o.size = size;
  return o;
}

Obstacle Obstacle::Sphere(const Eigen::Vector3d& centre, double radius) {
  Obstacle o;
  o.type = ShapeType::kSphere;
  o.pose = Eigen::Isometry3d::Identity();
  o.pose.translation() = centre;
  o.radius = radius;
  return o;
}

Obstacle Obstacle::Cylinder(const Eigen::Isometry3d& pose, double radius, double length) {
  Obstacle o;
  o.type = ShapeType::kCylinder;
  o.pose = pose;
  o.radius = radius;
  o.length = length;
  return o;
}

Obstacle Obstacle::Mesh(const Eigen::Isometry3d& pose, std::vector<Eigen::Vector3d> vertices,
                        std::vector<Eigen::Vector3i> triangles) {
  Obstacle o;
  o.type = ShapeType::kMesh;
  o.pose = pose;
  o.vertices = std::move(vertices);
  o.triangles = std::move(triangles);
  return o;
}

Status Obstacle::Validate(const std::string& prefix) const {
  using checks::CheckDimension;
  AQUAVIS_RETURN_IF_ERROR(checks::CheckRigid(prefix + "pose", pose));
  switch (type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      AQUAVIS_RETURN_IF_ERROR(CheckDimension(prefix + "size.x", size.x()));
      AQUAVIS_RETURN_IF_ERROR(CheckDimension(prefix + "size.y", size.y()));
      AQUAVIS_RETURN_IF_ERROR(CheckDimension(prefix + "size.z", size.z()));
      break;
    case ShapeType::kSphere:
      AQUAVIS_RETURN_IF_ERROR(CheckDimension(prefix + "radius", radius));
      break;
    case ShapeType::kCylinder:
      AQUAVIS_RETURN_IF_ERROR(CheckDimension(prefix + "radius", radius));
      AQUAVIS_RETURN_IF_ERROR(CheckDimension(prefix + "length", length));
      break;
    case ShapeType::kMesh: {
      if (triangles.empty())
        return Status::InvalidArgument(prefix + "triangles", "must not be empty");
      for (std::size_t i = 0; i < vertices.size(); ++i) {
        AQUAVIS_RETURN_IF_ERROR(checks::CheckPosition(
            prefix + "vertices[" + std::to_string(i) + "]", pose * vertices[i]));
      }
      const int n = static_cast<int>(vertices.size());
      for (std::size_t i = 0; i < triangles.size(); ++i) {
        const Eigen::Vector3i& t = triangles[i];
        for (int k = 0; k < 3; ++k) {
          if (t[k] < 0 || t[k] >= n) {
            return Status::InvalidArgument(prefix + "triangles[" + std::to_string(i) + "]",
                                           "vertex index " + std::to_string(t[k]) +
                                               " out of range [0, " + std::to_string(n) + ")");
          }
        }
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
          return Status::InvalidArgument(prefix + "triangles[" + std::to_string(i) + "]",
                                         "repeats a vertex index");
        }
        // A zero-area triangle is a segment: FCL's BVH build and distance queries degrade on
        // them (millions made a 9 MB request hold 2 GB for 12 s), and dropping one could drop
        // a thin obstacle, so it is refused with its index.
        const Eigen::Vector3d a = vertices[t[0]], b = vertices[t[1]], c = vertices[t[2]];
        const double scale =
            std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
        if (!((b - a).cross(c - a).norm() > 1e-12 * scale)) {
          return Status::InvalidArgument(
              prefix + "triangles[" + std::to_string(i) + "]",
              "degenerate (zero area: its vertices are collinear or coincide); remove it, or "
              "model a thin obstacle as a box or cylinder");
        }
      }
      break;
    }
  }
  return Status::Ok();
}

}  // namespace aquavis

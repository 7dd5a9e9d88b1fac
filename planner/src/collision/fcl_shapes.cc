#include "collision/fcl_shapes.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <vector>

namespace aquavis::internal {

fcl::Transform3d ToFcl(const Eigen::Isometry3d& iso) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = iso.linear();
  t.translation() = iso.translation();
  return t;
}

GeometryPtr MakeGeometry(const Obstacle& o) {
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      return std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(o.radius);
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(o.radius, o.length);
    case ShapeType::kMesh: {
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Triangle> tris;
      tris.reserve(o.triangles.size());
      for (const auto& t : o.triangles) tris.emplace_back(t[0], t[1], t[2]);
      model->beginModel();
      model->addSubModel(o.vertices, tris);
      model->endModel();
      model->computeLocalAABB();
      return model;
    }
  }
  return nullptr;
}

// The eight corners of a centred box of full extents `size`.
std::array<Eigen::Vector3d, 8> BoxCorners(const Eigen::Vector3d& size) {
  std::array<Eigen::Vector3d, 8> c;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    c[i] = Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                           (i & 4) ? h.z() : -h.z());
  }
  return c;
}

Eigen::Vector3d BoxSupport(const Eigen::Vector3d& size, const Pose& pose,
                           const Eigen::Vector3d& dir) {
  const Eigen::Vector3d d_body = pose.orientation.conjugate() * dir;
  const Eigen::Vector3d h = 0.5 * size;
  const Eigen::Vector3d corner(d_body.x() >= 0 ? h.x() : -h.x(), d_body.y() >= 0 ? h.y() : -h.y(),
                               d_body.z() >= 0 ? h.z() : -h.z());
  return pose.ToWorld(corner);
}

}  // namespace aquavis::internal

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

}  // namespace aquavis::internal

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "collision/segment_tests.h"
#include "collision/world_impl.h"

namespace aquavis {

using fcl::CollisionObjectd;

bool CollisionWorld::SegmentFree(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const Eigen::Vector3d axis = to - from;
  const double len = axis.norm();
  if (len < 1e-9 || impl_->objects.empty()) return true;
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / len).toRotationMatrix();
  t.translation() = 0.5 * (from + to);
  // A capsule of negligible radius stands in for the segment.
  CollisionObjectd seg(std::make_shared<fcl::Capsuled>(1e-4, len), t);
  struct Data {
    const Impl* impl;
    CollisionObjectd* seg;
    bool hit = false;
  } data{impl_.get(), &seg};
  auto cb = [](CollisionObjectd* o1, CollisionObjectd* o2, void* p) {
    auto* d = static_cast<Data*>(p);
    CollisionObjectd* other = o1 == d->seg ? o2 : o1;
    fcl::CollisionRequestd req;
    req.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::CollisionResultd res;
    fcl::collide(d->seg, other, req, res);
    d->hit = res.isCollision();
    return d->hit;  // stop at the first hit
  };
  impl_->manager.collide(&seg, &data, cb);
  return !data.hit;
}

bool CollisionWorld::SightLineFree(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                   double end_tolerance) const {
  const Eigen::Vector3d ray = target - eye;
  const double len = ray.norm();
  // Cloud boxes leave end_tolerance of the line untested, the other shapes at most 1 mm.
  const double cloud_tol = end_tolerance;
  const double shape_tol = std::min(end_tolerance, kPrimitiveSightTolerance);
  if (len <= shape_tol || impl_->objects.empty()) return true;
  const auto cut = [&](double tol) { return eye + ray * (std::max(0.0, len - tol) / len); };
  const Eigen::Vector3d shape_end = cut(shape_tol), cloud_end = cut(cloud_tol);
  const auto meets = [&](std::size_t i) {
    const bool voxel = impl_->pieces[i].type == ShapeType::kVoxel;
    return impl_->PieceMeetsSegment(i, eye, voxel ? cloud_end : shape_end);
  };
  if (impl_->options.candidates == CandidateIndex::kGrid) {
    // The grid, queried with the boxes of pieces of the line about two cells long (a long
    // diagonal line's own box would hold most of the map), in order from the eye, stopping at
    // the first piece met.
    const double span = len - shape_tol;
    const double cell = std::max(impl_->grid.cell(), internal::AabbGrid::kMinCell);
    const int chunks = std::max(1, static_cast<int>(std::ceil(span / (2 * cell))));
    bool hit = false;
    for (int c = 0; c < chunks && !hit; ++c) {
      const Eigen::Vector3d p0 = eye + (shape_end - eye) * (double(c) / chunks);
      const Eigen::Vector3d p1 = eye + (shape_end - eye) * (double(c + 1) / chunks);
      const Eigen::Vector3d lo = p0.cwiseMin(p1).array() - 1e-9,
                            hi = p0.cwiseMax(p1).array() + 1e-9;
      impl_->grid.ForEachOverlap(lo, hi, [&](std::size_t i) { hit = hit || meets(i); });
    }
    return !hit;
  }
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray / len).toRotationMatrix();
  t.translation() = 0.5 * (eye + shape_end);
  // The broadphase with a capsule of negligible radius; each candidate tested exactly.
  CollisionObjectd seg(std::make_shared<fcl::Capsuled>(1e-4, len - shape_tol), t);
  struct Data {
    const Impl* impl;
    const CollisionObjectd* seg;
    Eigen::Vector3d a, shape_end, cloud_end;
    bool hit = false;
  } data{impl_.get(), &seg, eye, shape_end, cloud_end};
  auto cb = [](CollisionObjectd* o1, CollisionObjectd* o2, void* p) {
    auto* d = static_cast<Data*>(p);
    CollisionObjectd* other = o1 == d->seg ? o2 : o1;
    const auto i = static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(other->getUserData()));
    const bool voxel = d->impl->pieces[i].type == ShapeType::kVoxel;
    d->hit = d->impl->PieceMeetsSegment(i, d->a, voxel ? d->cloud_end : d->shape_end);
    return d->hit;  // stop at the first hit
  };
  impl_->manager.collide(&seg, &data, cb);
  return !data.hit;
}

bool CollisionWorld::Impl::PieceMeetsSegment(std::size_t i, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b) const {
  const Obstacle& o = pieces[i];
  const Eigen::Isometry3d inv = o.pose.inverse();
  const Eigen::Vector3d la = inv * a, lb = inv * b;
  switch (o.type) {
    case ShapeType::kVoxel: {
      const Eigen::Vector3d h = 0.5 * o.size - Eigen::Vector3d::Constant(Growth(owner[i]));
      return internal::SegmentMeetsBox(la, lb, -h, h);
    }
    case ShapeType::kBox:
      return internal::SegmentMeetsBox(la, lb, -0.5 * o.size, 0.5 * o.size);
    case ShapeType::kSphere:
      return internal::SegmentMeetsSphere(la, lb, o.radius);
    case ShapeType::kCylinder:
      return internal::SegmentMeetsCylinder(la, lb, o.radius, 0.5 * o.length);
    case ShapeType::kMesh:  // a piece is one triangle (SplitIntoPieces)
      return internal::SegmentMeetsTriangle(la, lb, o.vertices);
  }
  return true;
}

double CollisionWorld::sight_tolerance() const {
  return impl_->voxel_size > 0 ? std::sqrt(3.0) * impl_->voxel_size : kPrimitiveSightTolerance;
}

}  // namespace aquavis

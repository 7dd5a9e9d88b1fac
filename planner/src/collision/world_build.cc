#include <fcl/geometry/shape/convex.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include "collision/fcl_shapes.h"
#include "collision/voxel_boxes.h"
#include "collision/world_impl.h"

namespace aquavis {

using fcl::CollisionObjectd;
using internal::GeometryPtr;

const char* ToString(CandidateIndex i) {
  switch (i) {
    case CandidateIndex::kGrid:
      return "grid";
    case CandidateIndex::kFclTree:
      return "fcl_tree";
  }
  return "UNKNOWN";
}

const char* ToString(CloudRepresentation r) {
  switch (r) {
    case CloudRepresentation::kMergedBoxes:
      return "merged_boxes";
    case CloudRepresentation::kVoxelBoxes:
      return "voxel_boxes";
  }
  return "UNKNOWN";
}

CollisionWorld::CollisionWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;
CollisionWorld::~CollisionWorld() = default;

StatusOr<CollisionWorld> CollisionWorld::Create(const Scene& scene,
                                                const CollisionWorldOptions& options) {
  return Create(scene, options, StopCondition::Never());
}

namespace {
std::string HexDouble(double v) {
  std::array<char, 40> text{};
  std::snprintf(text.data(), text.size(), "%a", v);
  return text.data();
}

Status Stopped(StopReason reason, const char* stage) {
  return Status::Cancelled(std::string("stopped (") + ToString(reason) + ") " + stage);
}
}  // namespace

Status CollisionWorld::Impl::AddCloudBoxes(const Scene& scene, const StopCondition& stop) {
  if (scene.obstacle_points().empty()) return Status::Ok();
  const double v = scene.voxel_size;
  const bool merge = options.cloud == CloudRepresentation::kMergedBoxes;
  StatusOr<internal::VoxelBoxes> cells = Status::Ok();
  if (scene.prepared_obstacles) {
    // What depends only on the points and the options (not on the start and the goal) is
    // computed once per prepared cloud: the voxel count per voxel size, then the interpretation
    // up to hole closing per option set (voxel_boxes.h, InterpretedVoxels).
    const PreparedCloud& prepared = *scene.prepared_obstacles;
    const auto occupancy = prepared.Memo<StatusOr<internal::Occupancy>>(
        "occupancy " + HexDouble(v), [&] { return internal::CountVoxels(prepared.points(), v); },
        [](const StatusOr<internal::Occupancy>& o) { return o.ok() ? o->bytes() : 0; });
    if (!occupancy->ok()) return occupancy->status();
    const MapInterpretation& m = options.interpretation;
    const auto interpreted = prepared.Memo<internal::InterpretedVoxels>(
        "interpreted " + HexDouble(v) + " gaps " + std::to_string(options.close_single_voxel_gaps) +
            " on " + std::to_string(m.enabled) + " min " + std::to_string(m.isolated_min_points) +
            " radius " + HexDouble(m.isolated_radius) + " surfaces " +
            std::to_string(m.close_surfaces) + " span " + HexDouble(m.hole_span) + " edge " +
            HexDouble(m.edge_margin) + " margin " + HexDouble(m.margin) + " rims " +
            std::to_string(m.rim_margin > 0 || m.line_end_margin > 0),
        [&] {
          return internal::InterpretOccupancy(**occupancy, v, options.close_single_voxel_gaps, m);
        },
        [](const internal::InterpretedVoxels& i) { return i.bytes(); });
    cells = internal::FinishVoxels(*interpreted, v, merge, m);
  } else {
    cells = internal::VoxelizeCloud(scene.obstacle_cloud, v, merge, options.close_single_voxel_gaps,
                                    options.interpretation);
  }
  if (!cells.ok()) return cells.status();
  if (const StopReason r = stop.Check(); r != StopReason::kNone) {
    return Stopped(r, "after voxelizing the obstacle cloud");
  }
  num_voxels = cells->num_voxels;
  num_closed_gaps = cells->filled;
  num_cloud_boxes = cells->boxes.size() + cells->rim_boxes.size();
  map_report = cells->report;
  // The noise margin grows every box on each side: the body then clears the samples' surface
  // by the clearance plus the margin (a box grown by m contains the box's m-neighbourhood); the
  // rims' boxes grow by the rim margin besides.
  const double m = map_report.margin;  // 0 unless the stage ran
  obstacles.reserve(obstacles.size() + num_cloud_boxes);
  first_cloud = obstacles.size();
  cloud_plain = cells->boxes.size();
  voxel_size = v;
  const auto add = [&](const internal::VoxelBox& b, double grow) {
    Obstacle o;
    o.type = ShapeType::kVoxel;
    Eigen::Vector3d lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = double(b.lo[a]) * v - grow;
      hi[a] = double(b.hi[a] + 1) * v + grow;
    }
    o.size = hi - lo;
    o.pose.translation() = 0.5 * (lo + hi);
    obstacles.push_back(o);
  };
  for (const internal::VoxelBox& b : cells->boxes) add(b, m);
  for (const internal::VoxelBox& b : cells->rim_boxes) add(b, m + map_report.rim_margin);
  return Status::Ok();
}

void CollisionWorld::Impl::SplitIntoPieces() {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (o.type != ShapeType::kMesh) {
      pieces.push_back(o);
      owner.push_back(i);
      continue;
    }
    for (const Eigen::Vector3i& t : o.triangles) {
      Obstacle piece;
      piece.type = ShapeType::kMesh;
      piece.pose = o.pose;
      piece.vertices = {o.vertices[t[0]], o.vertices[t[1]], o.vertices[t[2]]};
      piece.triangles = {Eigen::Vector3i(0, 1, 2)};
      pieces.push_back(std::move(piece));
      owner.push_back(i);
    }
  }
}

Status CollisionWorld::Impl::BuildObjects(const StopCondition& stop) {
  std::vector<CollisionObjectd*> raw;
  raw.reserve(pieces.size());
  // Boxes of equal extents share one geometry (thousands of single voxels; saves an allocation
  // each).
  std::map<std::tuple<double, double, double>, GeometryPtr> box_geometry;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (i % kStopCheckEvery == kStopCheckEvery - 1) {
      if (const StopReason r = stop.Check(); r != StopReason::kNone) {
        return Stopped(r, "while building the collision objects");
      }
    }
    const Obstacle& o = pieces[i];
    GeometryPtr geometry;
    if (o.type == ShapeType::kMesh) {
      // A triangle as a three-vertex convex (FCL's TriangleP has no distance to boxes or convex
      // hulls); GJK needs only its support mapping, as for the swept hull.
      auto verts = std::make_shared<std::vector<Eigen::Vector3d>>(o.vertices);
      geometry =
          std::make_shared<fcl::Convexd>(verts, 0, std::make_shared<std::vector<int>>(), false);
    } else if (o.type == ShapeType::kVoxel) {
      GeometryPtr& shared = box_geometry[{o.size.x(), o.size.y(), o.size.z()}];
      if (!shared) shared = internal::MakeGeometry(o);
      geometry = shared;
    } else {
      geometry = internal::MakeGeometry(o);
    }
    auto obj = std::make_unique<CollisionObjectd>(geometry, internal::ToFcl(o.pose));
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)));
    obj->computeAABB();
    const fcl::AABBd& box = obj->getAABB();
    scene_min = i == 0 ? box.min_ : scene_min.cwiseMin(box.min_);
    scene_max = i == 0 ? box.max_ : scene_max.cwiseMax(box.max_);
    raw.push_back(obj.get());
    objects.push_back(std::move(obj));
  }
  manager.registerObjects(raw);
  manager.setup();
  if (options.candidates != CandidateIndex::kGrid) return Status::Ok();
  std::vector<Eigen::Vector3d> lo, hi;
  lo.reserve(objects.size());
  hi.reserve(objects.size());
  for (const auto& o : objects) {
    lo.push_back(o->getAABB().min_);
    hi.push_back(o->getAABB().max_);
  }
  grid = internal::AabbGrid(lo, hi);
  return Status::Ok();
}

StatusOr<CollisionWorld> CollisionWorld::Create(const Scene& scene,
                                                const CollisionWorldOptions& options,
                                                const StopCondition& stop) {
  StatusOr<ValidatedScene> valid = ValidatedScene::Check(scene, "scene.");
  if (!valid.ok()) return valid.status();
  return Create(*valid, options, stop);
}

StatusOr<CollisionWorld> CollisionWorld::Create(const ValidatedScene& valid,
                                                const CollisionWorldOptions& options,
                                                const StopCondition& stop) {
  const Scene& scene = valid.get();
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->obstacles = scene.obstacles;
  AQUAVIS_RETURN_IF_ERROR(impl->AddCloudBoxes(scene, stop));
  impl->SplitIntoPieces();
  AQUAVIS_RETURN_IF_ERROR(impl->BuildObjects(stop));
  return CollisionWorld(std::move(impl));
}

const std::vector<Obstacle>& CollisionWorld::obstacles() const { return impl_->obstacles; }
std::size_t CollisionWorld::num_voxels() const { return impl_->num_voxels; }
const MapReport& CollisionWorld::map_report() const { return impl_->map_report; }
Eigen::AlignedBox3d CollisionWorld::bounds() const {
  if (impl_->objects.empty()) return {};
  return {impl_->scene_min, impl_->scene_max};
}
std::size_t CollisionWorld::num_cloud_boxes() const { return impl_->num_cloud_boxes; }
std::size_t CollisionWorld::num_closed_gaps() const { return impl_->num_closed_gaps; }

}  // namespace aquavis

#include "aquavis/scenes/builtin_scenes.h"

#include <cmath>
#include <cstdint>

#include "aquavis/planner/rng.h"
#include "aquavis/scenes/hard_scenes.h"

namespace aquavis {
namespace {
constexpr double kPi = 3.14159265358979323846;

}  // namespace

BuiltinScene PillarsScene() {
  BuiltinScene b;
  b.name = "pillars";
  b.description =
      "12 m straight line past three pillars with feature patches 1.2 m above the path; sea floor "
      "as an obstacle cloud";
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(12, 0, 0);
  const double radius = 0.4, y_pillar = 2.2, floor_z = -1.6, top_z = 4.0;
  Rng rng(20210815);
  for (double x : {3.0, 6.0, 9.0}) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y_pillar, 0.5 * (floor_z + top_z));
    b.scene.obstacles.push_back(Obstacle::Cylinder(pose, radius, top_z - floor_z));
    // Feature patch on the face towards the path: +-50 degrees of arc, z in [0.9, 1.5].
    for (int ia = 0; ia <= 20; ++ia) {
      for (int iz = 0; iz <= 15; ++iz) {
        const double th = (-50.0 + 5.0 * ia) * kPi / 180.0, z = 0.9 + 0.04 * iz;
        b.scene.feature_cloud.emplace_back(
            float(x + radius * std::sin(th) + rng.Uniform(-0.005, 0.005)),
            float(y_pillar - radius * std::cos(th)), float(z + rng.Uniform(-0.005, 0.005)));
      }
    }
  }
  // Sparse texture elsewhere: isolated features that DBSCAN must reject as noise.
  for (int i = 0; i < 60; ++i) {
    b.scene.feature_cloud.emplace_back(float(rng.Uniform(-1, 13)), float(rng.Uniform(-3, 3)),
                                       float(floor_z + 0.01));
  }
  // Sea floor as an obstacle cloud, 0.1 m spacing, voxelized at 0.2 m.
  b.scene.voxel_size = 0.2;
  for (int ix = 0; ix <= 160; ++ix) {
    for (int iy = 0; iy <= 100; ++iy) {
      b.scene.obstacle_cloud.emplace_back(float(-2.0 + 0.1 * ix), float(-4.0 + 0.1 * iy),
                                          float(floor_z - 0.1));
    }
  }
  return b;
}

namespace {

// A feature patch: points on a planar rectangle centred at c with in-plane axes u, v.
void Patch(PointCloud* cloud, Rng* rng, const Eigen::Vector3d& c, const Eigen::Vector3d& u,
           const Eigen::Vector3d& v, double half_u, double half_v, double spacing) {
  const int nu = int(std::lround(2 * half_u / spacing)),
            nv = int(std::lround(2 * half_v / spacing));
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const Eigen::Vector3d p = c + (-half_u + spacing * i + rng->Uniform(-0.005, 0.005)) * u +
                                (-half_v + spacing * j + rng->Uniform(-0.005, 0.005)) * v;
      cloud->emplace_back(p.cast<float>());
    }
  }
}

void SeaFloor(Scene* s, double z, double x0, double x1, double y0, double y1) {
  s->voxel_size = 0.2;
  const int nx = int(std::lround((x1 - x0) / 0.1)), ny = int(std::lround((y1 - y0) / 0.1));
  for (int ix = 0; ix <= nx; ++ix) {
    for (int iy = 0; iy <= ny; ++iy) {
      s->obstacle_cloud.emplace_back(float(x0 + 0.1 * ix), float(y0 + 0.1 * iy), float(z - 0.1));
    }
  }
}

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

}  // namespace

BuiltinScene OpenWaterScene() {
  BuiltinScene b;
  b.name = "open_water";
  b.description = "no obstacles; three feature blobs 3 m to the left of the path";
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(12, 0, 0);
  Rng rng(7001);
  for (double x : {3.0, 6.0, 9.0}) {
    for (int k = 0; k < 120; ++k) {
      b.scene.feature_cloud.emplace_back(float(x + rng.Uniform(-0.15, 0.15)),
                                         float(3.0 + rng.Uniform(-0.15, 0.15)),
                                         float(rng.Uniform(-0.15, 0.15)));
    }
  }
  return b;
}

BuiltinScene ShipwreckScene() {
  BuiltinScene b;
  b.name = "shipwreck";
  b.description = "a 9 m hull 3.4 m to the left of the path, feature patches along its side";
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(12, 0, 0);
  const double floor_z = -1.8, yc = 3.4, half_w = 1.2, top = 0.6;
  // Solid primitives (a triangle mesh would be a surface only: FCL cannot tell its inside):
  // the hull, a narrower keel under it and a deckhouse.
  b.scene.obstacles.push_back(Obstacle::Box(At(6.0, yc, 0.5 * (floor_z + 0.9 + top)),
                                            {9.0, 2 * half_w, top - floor_z - 0.9}));
  b.scene.obstacles.push_back(Obstacle::Box(At(6.0, yc, floor_z + 0.45), {8.4, 1.6, 0.9}));
  b.scene.obstacles.push_back(Obstacle::Box(At(5.5, yc + 0.3, top + 0.4), {3.0, 1.2, 0.8}));
  SeaFloor(&b.scene, floor_z, -2, 14, -4, 7);
  Rng rng(7002);
  const Eigen::Vector3d ux = Eigen::Vector3d::UnitX(), uz = Eigen::Vector3d::UnitZ();
  for (double x : {2.5, 4.5, 6.5, 8.5}) {  // side patches facing the path (-y)
    Patch(&b.scene.feature_cloud, &rng, {x, yc - half_w - 0.01, -0.3}, ux, uz, 0.3, 0.3, 0.05);
  }
  for (double x : {3.5, 7.5}) {  // deck edge
    Patch(&b.scene.feature_cloud, &rng, {x, yc - half_w + 0.3, top + 0.01}, ux,
          Eigen::Vector3d::UnitY(), 0.3, 0.2, 0.05);
  }
  return b;
}

BuiltinScene ClutterScene(std::uint64_t seed) {
  BuiltinScene b;
  b.name = "clutter:" + std::to_string(seed);
  b.description = "18 random boxes in the corridor of a 12 m line";
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(12, 0, 0);
  Rng rng(0xc1077e4ULL + seed * 7919);
  while (b.scene.obstacles.size() < 18) {
    const Eigen::Vector3d c(rng.Uniform(1.5, 10.5), rng.Uniform(-3, 3), rng.Uniform(-2, 2));
    const Eigen::Vector3d size(rng.Uniform(0.3, 1.2), rng.Uniform(0.3, 1.2), rng.Uniform(0.3, 1.2));
    const double keep_out = 1.5 + 0.5 * size.norm();
    if ((c - b.start.position).norm() < keep_out || (c - b.goal).norm() < keep_out) continue;
    Eigen::Isometry3d pose = At(c.x(), c.y(), c.z());
    pose.linear() =
        Eigen::AngleAxisd(rng.Uniform(-kPi, kPi), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    b.scene.obstacles.push_back(Obstacle::Box(pose, size));
    if (rng.Uniform(0, 1) < 0.5) {  // features on the side towards the line
      const double side = c.y() > 0 ? -1.0 : 1.0;
      const Eigen::Vector3d face = c + Eigen::Vector3d(0, side * (0.5 * size.norm() + 0.05), 0);
      Patch(&b.scene.feature_cloud, &rng, face, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
            0.15, 0.15, 0.05);
    }
  }
  return b;
}

BuiltinScene NarrowPassageScene() {
  BuiltinScene b;
  b.name = "narrow_passage";
  b.description =
      "a wall across the line with one 2.6 m window 4.5 m to the left, and a cup on the line in "
      "front of it that traps a straight start";
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(12, 0, 0);
  const double x = 7.0, t = 0.4, wy = 4.5, half = 1.3, extent = 12.0;
  // The wall (x = 7, 24 x 24 m) with the window at y in [3.2, 5.8], z in [-1.3, 1.3].
  b.scene.obstacles.push_back(
      Obstacle::Box(At(x, (wy + half + extent) / 2, 0), {t, extent - wy - half, 2 * extent}));
  b.scene.obstacles.push_back(
      Obstacle::Box(At(x, (wy - half - extent) / 2, 0), {t, wy - half + extent, 2 * extent}));
  b.scene.obstacles.push_back(
      Obstacle::Box(At(x, wy, (half + extent) / 2), {t, 2 * half, extent - half}));
  b.scene.obstacles.push_back(
      Obstacle::Box(At(x, wy, -(half + extent) / 2), {t, 2 * half, extent - half}));
  // A cup open towards the start, its bottom the wall: concave, so a straight start is trapped.
  const double cx0 = 4.0, cy = 2.6, cd = x - cx0;
  b.scene.obstacles.push_back(Obstacle::Box(At(cx0 + cd / 2, cy, 0), {cd, t, 2 * cy + t}));
  b.scene.obstacles.push_back(Obstacle::Box(At(cx0 + cd / 2, -cy, 0), {cd, t, 2 * cy + t}));
  b.scene.obstacles.push_back(Obstacle::Box(At(cx0 + cd / 2, 0, cy), {cd, 2 * cy + t, t}));
  b.scene.obstacles.push_back(Obstacle::Box(At(cx0 + cd / 2, 0, -cy), {cd, 2 * cy + t, t}));
  Rng rng(7004);
  Patch(&b.scene.feature_cloud, &rng, {x - t / 2 - 0.01, wy + half + 0.6, 0.5},
        Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 0.2, 0.2, 0.05);
  return b;
}

namespace {
// "prefix:N" with N decimal (at most 18 digits): N, else nullopt.
std::optional<std::uint64_t> SeedAfter(std::string_view name, std::string_view prefix) {
  if (name.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string digits(name.substr(prefix.size()));
  if (digits.empty() || digits.size() > 18 ||
      digits.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  return std::stoull(digits);
}
}  // namespace

std::optional<BuiltinScene> MakeBuiltinScene(std::string_view name) {
  constexpr std::string_view kCloud = ".cloud";
  if (name.size() > kCloud.size() && name.substr(name.size() - kCloud.size()) == kCloud) {
    std::optional<BuiltinScene> base =
        MakeBuiltinScene(name.substr(0, name.size() - kCloud.size()));
    if (!base) return std::nullopt;
    return SurfaceCloudForm(*base, 0.05, 0.1);
  }
  if (name == "seabed_pillars") return SeabedPillarsScene();
  if (name == "seabed_hull") return SeabedHullScene();
  if (name == "ledge") return LedgeScene();
  if (name == "wall_gap") return WallGapScene();
  if (name == "column_forest") return ColumnForestScene(1);
  if (name == "dense_clutter") return DenseClutterScene(1);
  if (auto seed = SeedAfter(name, "column_forest:")) return ColumnForestScene(*seed);
  if (auto seed = SeedAfter(name, "dense_clutter:")) return DenseClutterScene(*seed);
  if (auto seed = SeedAfter(name, "occluders:")) return OccluderScene(*seed);
  if (name == "pillars") return PillarsScene();
  if (name == "open_water") return OpenWaterScene();
  if (name == "shipwreck") return ShipwreckScene();
  if (name == "narrow_passage") return NarrowPassageScene();
  if (name == "clutter") return ClutterScene(1);
  if (auto seed = SeedAfter(name, "clutter:")) return ClutterScene(*seed);
  return std::nullopt;
}

std::vector<std::string> BuiltinSceneNames() {
  std::vector<std::string> names = {"pillars", "open_water", "shipwreck", "clutter",
                                    "narrow_passage"};
  for (const std::string& h : HardSceneNames()) names.push_back(h);
  return names;
}

}  // namespace aquavis

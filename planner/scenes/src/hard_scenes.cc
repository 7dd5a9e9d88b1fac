#include "aquavis/scenes/hard_scenes.h"

#include <algorithm>
#include <cmath>

#include "aquavis/planner/rng.h"

namespace aquavis {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kRoute = 16.0;      // metres along world x
constexpr double kSeabedTop = -1.0;  // metres, below the path at z = 0

Eigen::Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

BuiltinScene Route(const std::string& name, const std::string& description) {
  BuiltinScene b;
  b.name = name;
  b.description = description;
  b.start = Pose::FromXyzRpy(0, 0, 0, 0, 0, 0);
  b.goal = Eigen::Vector3d(kRoute, 0, 0);
  b.scene.voxel_size = 0.1;
  return b;
}

// A slab under the whole route: x in [-4, 20], y in [-6, 6], top at kSeabedTop, 0.4 m thick.
void Seabed(Scene* s) {
  s->obstacles.push_back(Obstacle::Box(At(8.0, 0.0, kSeabedTop - 0.2), {24.0, 12.0, 0.4}));
}

// Features on a rectangle centred at c spanned by unit u, v (half sizes hu, hv), 4 cm apart.
void Features(Scene* s, Rng* rng, const Eigen::Vector3d& c, const Eigen::Vector3d& u,
              const Eigen::Vector3d& v, double hu, double hv) {
  const int na = int(std::floor(2 * hu / 0.04 + 1e-9)), nb = int(std::floor(2 * hv / 0.04 + 1e-9));
  for (int i = 0; i <= na; ++i) {
    for (int j = 0; j <= nb; ++j) {
      const double a = -hu + 0.04 * i, b = -hv + 0.04 * j;
      const Eigen::Vector3d p =
          c + (a + rng->Uniform(-0.005, 0.005)) * u + (b + rng->Uniform(-0.005, 0.005)) * v;
      s->feature_cloud.push_back(p.cast<float>());
    }
  }
}

// Grid points on the rectangle [0, a] x [0, b] spanned by unit u, v from `origin`, <= `spacing`
// apart, edges included.
void Face(PointCloud* out, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, double a,
          const Eigen::Vector3d& v, double b, double spacing) {
  const int na = std::max(1, int(std::ceil(a / spacing))),
            nb = std::max(1, int(std::ceil(b / spacing)));
  for (int i = 0; i <= na; ++i) {
    for (int j = 0; j <= nb; ++j) {
      out->push_back((origin + (a * i / na) * u + (b * j / nb) * v).cast<float>());
    }
  }
}

}  // namespace

BuiltinScene SeabedPillarsScene() {
  BuiltinScene b =
      Route("seabed_pillars", "16 m over a seabed 1 m below, four pillars on it beside the route");
  Seabed(&b.scene);
  Rng rng(1001);
  const double top = 3.0, r = 0.4;
  int k = 0;
  for (double x : {3.5, 6.5, 9.5, 12.5}) {
    const double y = (k++ % 2 == 0 ? 1.0 : -1.0) * 2.0;
    b.scene.obstacles.push_back(
        Obstacle::Cylinder(At(x, y, 0.5 * (kSeabedTop + top)), r, top - kSeabedTop));
    const double side = y > 0 ? -1.0 : 1.0;
    Features(&b.scene, &rng, {x, y + side * (r + 0.01), 0.6}, Eigen::Vector3d::UnitX(),
             Eigen::Vector3d::UnitZ(), 0.25, 0.3);
  }
  return b;
}

BuiltinScene SeabedHullScene() {
  BuiltinScene b = Route("seabed_hull", "16 m past a 9 m hull resting on the seabed 3.4 m left");
  Seabed(&b.scene);
  Rng rng(1002);
  const double y = 3.4, h = 2.4;
  b.scene.obstacles.push_back(Obstacle::Box(At(8.0, y, kSeabedTop + 0.5 * h, 0.05), {9.0, h, h}));
  b.scene.obstacles.push_back(
      Obstacle::Box(At(8.5, y, kSeabedTop + h + 0.5, 0.05), {3.0, 1.6, 1.0}));
  for (double x : {5.0, 8.0, 11.0}) {
    Features(&b.scene, &rng, {x, y - 0.5 * h - 0.01, 0.0}, Eigen::Vector3d::UnitX(),
             Eigen::Vector3d::UnitZ(), 0.3, 0.3);
  }
  Features(&b.scene, &rng, {9.5, y - 0.5 * h + 0.2, kSeabedTop + h + 0.01},
           Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 0.4, 0.15);
  return b;
}

BuiltinScene LedgeScene() {
  BuiltinScene b = Route("ledge", "16 m under a ledge overhanging the route from a rock wall");
  Seabed(&b.scene);
  Rng rng(1003);
  // The wall at y = 2.4 .. 3.0 from the seabed up to 2 m; the ledge from it over the route.
  b.scene.obstacles.push_back(Obstacle::Box(At(8.0, 2.7, 0.5, 0.0), {12.0, 0.6, 3.0}));
  b.scene.obstacles.push_back(Obstacle::Box(At(8.0, 0.0, 1.0, 0.0), {8.0, 5.4, 0.4}));
  for (double x : {5.5, 8.0, 10.5}) {
    Features(&b.scene, &rng, {x, 0.8, 0.79}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
             0.25, 0.25);
    Features(&b.scene, &rng, {x + 1.2, 2.39, 0.0}, Eigen::Vector3d::UnitX(),
             Eigen::Vector3d::UnitZ(), 0.25, 0.25);
  }
  return b;
}

BuiltinScene ColumnForestScene(std::uint64_t seed) {
  BuiltinScene b = Route("column_forest:" + std::to_string(seed),
                         "16 m through a jittered lattice of thin columns on a seabed");
  Seabed(&b.scene);
  Rng rng(0xf04e57ULL + 7919 * seed);
  const double r = 0.06, top = 2.0, pitch = 2.4, jitter = 0.2;
  int index = 0;
  for (int ix = 0; ix < 5; ++ix) {
    for (int iy = 0; iy < 5; ++iy) {
      const double x = 3.0 + pitch * ix, y = -4.8 + pitch * iy;
      const Eigen::Vector3d c(x + rng.Uniform(-jitter, jitter), y + rng.Uniform(-jitter, jitter),
                              0.5 * (kSeabedTop + top));
      b.scene.obstacles.push_back(Obstacle::Cylinder(At(c.x(), c.y(), c.z()), r, top - kSeabedTop));
      if (index++ % 3 == 0) {
        const double side = c.y() > 0 ? -1.0 : 1.0;
        Features(&b.scene, &rng, {c.x(), c.y() + side * (r + 0.01), 0.3}, Eigen::Vector3d::UnitX(),
                 Eigen::Vector3d::UnitZ(), 0.05, 0.3);
      }
    }
  }
  return b;
}

BuiltinScene WallGapScene() {
  BuiltinScene b = Route("wall_gap", "16 m to a wall across the route with one gap 3.5 m left");
  Seabed(&b.scene);
  Rng rng(1005);
  const double x = 8.0, t = 0.3, gy = 3.5, gz = 0.5, half = 1.2, ylo = -6.0, yhi = 6.0;
  const double zlo = kSeabedTop, zhi = 4.0;
  auto slab = [&](double y0, double y1, double z0, double z1) {
    b.scene.obstacles.push_back(
        Obstacle::Box(At(x, 0.5 * (y0 + y1), 0.5 * (z0 + z1)), {t, y1 - y0, z1 - z0}));
  };
  slab(ylo, gy - half, zlo, zhi);              // right of the gap
  slab(gy + half, yhi, zlo, zhi);              // left of it
  slab(gy - half, gy + half, zlo, gz - half);  // below
  slab(gy - half, gy + half, gz + half, zhi);  // above
  Features(&b.scene, &rng, {x - 0.5 * t - 0.01, gy, gz + half + 0.3}, Eigen::Vector3d::UnitY(),
           Eigen::Vector3d::UnitZ(), 0.4, 0.2);
  Features(&b.scene, &rng, {x - 0.5 * t - 0.01, gy - half - 0.4, gz}, Eigen::Vector3d::UnitY(),
           Eigen::Vector3d::UnitZ(), 0.2, 0.4);
  return b;
}

BuiltinScene DenseClutterScene(std::uint64_t seed) {
  BuiltinScene b = Route("dense_clutter:" + std::to_string(seed),
                         "16 m through 25 yawed boxes in an 8 x 6 x 3 m region");
  Rng rng(0xde75eULL + 104729 * seed);
  while (b.scene.obstacles.size() < 25) {
    const Eigen::Vector3d c(rng.Uniform(4, 12), rng.Uniform(-3, 3), rng.Uniform(-1.5, 1.5));
    const Eigen::Vector3d size(rng.Uniform(0.3, 1.2), rng.Uniform(0.3, 1.2), rng.Uniform(0.3, 1.2));
    b.scene.obstacles.push_back(
        Obstacle::Box(At(c.x(), c.y(), c.z(), rng.Uniform(-kPi, kPi)), size));
    if (rng.Uniform(0, 1) < 0.5) {
      const double side = c.y() > 0 ? -1.0 : 1.0;
      Features(&b.scene, &rng, c + Eigen::Vector3d(0, side * (0.5 * size.norm() + 0.05), 0),
               Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), 0.15, 0.15);
    }
  }
  return b;
}

namespace {
enum class Station { kOpen, kPlate, kGrate, kWallFar, kPillarRing, kColumns };

// A block standing on the seabed whose face towards the route is at |y| = d, with a feature
// patch 1 cm off that face; returns the patch centre.
Eigen::Vector3d BlockWithPatch(Scene* s, Rng* rng, double x, double side, double d) {
  s->obstacles.push_back(Obstacle::Box(At(x, side * (d + 0.3), 0.5), {1.2, 0.6, 3.0}));
  Eigen::Vector3d c(x, side * (d - 0.01), 0.2);
  Features(s, rng, c, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), 0.3, 0.3);
  return c;
}

// Features all round a vertical cylinder (axis through (x, y)), 1 cm off it, heights z0..z1.
void RingFeatures(Scene* s, Rng* rng, double x, double y, double r, double z0, double z1) {
  const int na = int(std::ceil(2 * kPi * r / 0.04)), nz = int(std::floor((z1 - z0) / 0.04));
  for (int i = 0; i < na; ++i) {
    const double a = 2 * kPi * (i + rng->Uniform(-0.1, 0.1)) / na;
    for (int k = 0; k <= nz; ++k) {
      const double z = z0 + 0.04 * k + rng->Uniform(-0.005, 0.005);
      s->feature_cloud.emplace_back(float(x + (r + 0.01) * std::cos(a)),
                                    float(y + (r + 0.01) * std::sin(a)), float(z));
    }
  }
}

void AddStation(Scene* s, Rng* rng, Station kind, double x, double side, double d) {
  const double top = 2.0;
  switch (kind) {
    case Station::kOpen:
      BlockWithPatch(s, rng, x, side, d);
      break;
    case Station::kPlate: {
      const Eigen::Vector3d c = BlockWithPatch(s, rng, x, side, d);
      s->obstacles.push_back(Obstacle::Box(At(x, c.y() - side * 0.25, c.z()), {0.8, 0.01, 0.8}));
      break;
    }
    case Station::kGrate: {
      const Eigen::Vector3d c = BlockWithPatch(s, rng, x, side, d);
      for (int k = -3; k <= 3; ++k) {
        s->obstacles.push_back(
            Obstacle::Box(At(x + 0.16 * k, c.y() - side * 0.3, c.z()), {0.04, 0.04, 1.0}));
      }
      break;
    }
    case Station::kWallFar:
      s->obstacles.push_back(Obstacle::Box(At(x, side * (d + 0.1), 0.5), {2.4, 0.2, 3.0}));
      for (double dx : {-0.6, 0.6}) {
        Features(s, rng, {x + dx, side * (d + 0.21), 0.2}, Eigen::Vector3d::UnitX(),
                 Eigen::Vector3d::UnitZ(), 0.25, 0.3);
      }
      break;
    case Station::kPillarRing:
      s->obstacles.push_back(Obstacle::Cylinder(At(x, side * (d + 0.4), 0.5 * (kSeabedTop + top)),
                                                0.4, top - kSeabedTop));
      RingFeatures(s, rng, x, side * (d + 0.4), 0.4, -0.1, 0.5);
      break;
    case Station::kColumns: {
      BlockWithPatch(s, rng, x, side, d);
      for (double dx : {-0.3, 0.0, 0.3}) {
        s->obstacles.push_back(Obstacle::Cylinder(
            At(x + dx, side * (d - 0.35), 0.5 * (kSeabedTop + top)), 0.06, top - kSeabedTop));
      }
      break;
    }
  }
}
}  // namespace

BuiltinScene OccluderScene(std::uint64_t seed) {
  BuiltinScene b = Route("occluders:" + std::to_string(seed),
                         "16 m past six stations of patches behind plates, grates, walls, columns");
  Seabed(&b.scene);
  Rng rng(0x0cc1dULL + 15485863 * seed);
  std::vector<Station> kinds = {Station::kOpen,    Station::kPlate,      Station::kGrate,
                                Station::kWallFar, Station::kPillarRing, Station::kColumns};
  for (std::size_t i = kinds.size() - 1; i > 0; --i) {  // Fisher-Yates, seeded
    const auto j = static_cast<std::size_t>(rng.Uniform(0, double(i) + 1 - 1e-9));
    std::swap(kinds[i], kinds[j]);
  }
  const double first_side = rng.Uniform(0, 1) < 0.5 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const double x = 2.0 + 2.6 * double(i) + rng.Uniform(-0.3, 0.3);
    const double side = i % 2 == 0 ? first_side : -first_side;
    AddStation(&b.scene, &rng, kinds[i], x, side, rng.Uniform(1.6, 2.4));
  }
  return b;
}

std::vector<std::string> HardSceneNames() {
  return {"seabed_pillars", "seabed_hull",     "ledge",      "column_forest:1",
          "wall_gap",       "dense_clutter:1", "occluders:1"};
}

PointCloud SampleSurface(const Obstacle& o, double spacing) {
  PointCloud local;
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel: {
      const Eigen::Vector3d h = 0.5 * o.size;
      const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                            ez = Eigen::Vector3d::UnitZ();
      for (double s : {-1.0, 1.0}) {
        Face(&local, {s * h.x(), -h.y(), -h.z()}, ey, o.size.y(), ez, o.size.z(), spacing);
        Face(&local, {-h.x(), s * h.y(), -h.z()}, ex, o.size.x(), ez, o.size.z(), spacing);
        Face(&local, {-h.x(), -h.y(), s * h.z()}, ex, o.size.x(), ey, o.size.y(), spacing);
      }
      break;
    }
    case ShapeType::kCylinder: {
      const int na = std::max(8, int(std::ceil(2 * kPi * o.radius / spacing)));
      const int nz = std::max(1, int(std::ceil(o.length / spacing)));
      for (int i = 0; i < na; ++i) {
        const double a = 2 * kPi * i / na;
        for (int k = 0; k <= nz; ++k) {
          local.emplace_back(float(o.radius * std::cos(a)), float(o.radius * std::sin(a)),
                             float(-0.5 * o.length + o.length * k / nz));
        }
        const int nr = std::max(1, int(std::ceil(o.radius / spacing)));
        for (int j = 0; j < nr; ++j) {  // the caps
          const double rr = o.radius * j / nr;
          for (double z : {-0.5 * o.length, 0.5 * o.length}) {
            local.emplace_back(float(rr * std::cos(a)), float(rr * std::sin(a)), float(z));
          }
        }
      }
      break;
    }
    case ShapeType::kSphere: {
      const int nl = std::max(4, int(std::ceil(kPi * o.radius / spacing)));
      for (int i = 0; i <= nl; ++i) {
        const double lat = -0.5 * kPi + kPi * i / nl;
        const int na = std::max(1, int(std::ceil(2 * kPi * o.radius * std::cos(lat) / spacing)));
        for (int j = 0; j < na; ++j) {
          const double a = 2 * kPi * j / na;
          local.emplace_back(float(o.radius * std::cos(lat) * std::cos(a)),
                             float(o.radius * std::cos(lat) * std::sin(a)),
                             float(o.radius * std::sin(lat)));
        }
      }
      break;
    }
    case ShapeType::kMesh:
      for (const Eigen::Vector3i& t : o.triangles) {
        const Eigen::Vector3d a = o.vertices[t[0]], b = o.vertices[t[1]], c = o.vertices[t[2]];
        const int m =
            std::max(1, int(std::ceil(std::max((b - a).norm(), (c - a).norm()) / spacing)));
        for (int i = 0; i <= m; ++i) {
          for (int j = 0; i + j <= m; ++j) {
            local.push_back((a + (b - a) * i / m + (c - a) * j / m).cast<float>());
          }
        }
      }
      break;
  }
  PointCloud out;
  out.reserve(local.size());
  for (const Eigen::Vector3f& p : local) out.push_back((o.pose * p.cast<double>()).cast<float>());
  return out;
}

BuiltinScene SurfaceCloudForm(const BuiltinScene& scene, double spacing, double voxel_size) {
  BuiltinScene b = scene;
  b.name += ".cloud";
  b.scene.obstacles.clear();
  b.scene.voxel_size = voxel_size;
  for (const Obstacle& o : scene.scene.obstacles) {
    const PointCloud pts = SampleSurface(o, spacing);
    b.scene.obstacle_cloud.insert(b.scene.obstacle_cloud.end(), pts.begin(), pts.end());
  }
  return b;
}

}  // namespace aquavis

#include "aquavis/sim/worlds.h"

#include <cmath>

#include "aquavis/planner/objective_points.h"

namespace aquavis::sim {
namespace {

// The floor box whose top face is at z = top, under the whole mission.
Obstacle FloorBox(double top) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(6, 0, top - 0.5);
  return Obstacle::Box(pose, Eigen::Vector3d(60, 40, 1.0));
}

// `q` (shape frame) moved onto the surface of the box, sphere or cylinder `o`: the nearest face
// of a box, radially for a sphere, radially or to the nearer cap for a cylinder.
Eigen::Vector3d OntoSurface(const Obstacle& o, Eigen::Vector3d q) {
  if (o.type == ShapeType::kSphere) return q.normalized() * o.radius;
  if (o.type == ShapeType::kCylinder) {
    const Eigen::Vector2d r(q.x(), q.y());
    const double side = o.radius - r.norm(), cap = 0.5 * o.length - std::abs(q.z());
    if (side <= cap && r.norm() > 1e-9) {
      const Eigen::Vector2d on = r.normalized() * o.radius;
      return {on.x(), on.y(), q.z()};
    }
    q.z() = q.z() >= 0 ? 0.5 * o.length : -0.5 * o.length;
    return q;
  }
  const Eigen::Vector3d h = 0.5 * o.size;
  int axis = 0;
  double best = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double d = h[a] - std::abs(q[a]);
    if (d < best) best = d, axis = a;
  }
  q[axis] = q[axis] >= 0 ? h[axis] : -h[axis];
  return q;
}

// Up to 16 points of the solid's surface inside the region (a 7 x 7 x 7 grid of the box moved
// onto the surface, those still inside, then a farthest-point pick from the first).
std::vector<Eigen::Vector3d> RegionPoints(const Obstacle& o, const Eigen::AlignedBox3d& box) {
  std::vector<Eigen::Vector3d> on;
  const Eigen::AlignedBox3d grown(box.min().array() - 1e-6, box.max().array() + 1e-6);
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      for (int k = 0; k < 7; ++k) {
        const Eigen::Vector3d t(i / 6.0, j / 6.0, k / 6.0);
        const Eigen::Vector3d q = OntoSurface(o, box.min() + t.cwiseProduct(box.max() - box.min()));
        if (grown.contains(q)) on.push_back(q);
      }
    }
  }
  std::vector<Eigen::Vector3d> out = FarthestPointSubsample(on, 0, 16, 1e-12);
  for (Eigen::Vector3d& p : out) p = o.pose * p;
  return out;
}

void AddRegion(SimWorld* w, std::size_t obstacle, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi) {
  w->sim.features.push_back({obstacle, Eigen::AlignedBox3d(lo, hi)});
  w->feature_centres.push_back(w->sim.obstacles[obstacle].pose * (0.5 * (lo + hi)));
  w->feature_points.push_back(
      RegionPoints(w->sim.obstacles[obstacle], Eigen::AlignedBox3d(lo, hi)));
}

// The parts every world takes from its built-in scene: name, start, the prior map, the solids.
SimWorld FromScene(const BuiltinScene& b) {
  SimWorld w;
  w.name = b.name;
  w.description = b.description;
  w.start = b.start;
  w.legs = {{b.goal, "pass"}};
  w.prior = b.scene;
  w.prior.feature_cloud.clear();
  w.sim.obstacles = b.scene.obstacles;
  return w;
}

// Pillars with the feature patches `z_lo` to `z_hi` metres about the cylinders' centres (z = 1.2).
SimWorld Pillars(double z_lo, double z_hi) {
  SimWorld w = FromScene(PillarsScene());
  for (std::size_t i = 0; i < w.sim.obstacles.size(); ++i) {
    // +-50 degrees of arc towards -y: in the cylinder's frame the face region y < -0.4 cos 50.
    AddRegion(&w, i, {-0.32, -0.45, z_lo}, {0.32, -0.25, z_hi});
  }
  w.sim.obstacles.push_back(FloorBox(-1.6));
  return w;
}

}  // namespace

Scene SimWorld::Truth() const {
  Scene s;
  s.obstacles = sim.obstacles;
  return s;
}

SimWorld PillarsWorld() {
  // The built-in patches: world z in [0.9, 1.5], the cylinders centred at z = 1.2.
  return Pillars(-0.3, 0.3);
}

SimWorld PillarsLevelWorld() {
  SimWorld w = Pillars(-1.5, -0.9);  // world z in [-0.3, 0.3]: the path's height
  w.name = "pillars_level";
  w.description = "Pillars with the feature patches at path height";
  return w;
}

SimWorld ShipwreckWorld() {
  SimWorld w = FromScene(ShipwreckScene());
  // The hull: centre (6, 3.4, -0.15), extents 9 x 2.4 x 1.5; its side facing the path is
  // y = -1.2 in its frame, its deck z = 0.75.
  for (double x : {2.5, 4.5, 6.5, 8.5}) {
    AddRegion(&w, 0, {x - 6 - 0.3, -1.25, 0.25}, {x - 6 + 0.3, -1.15, 0.75});
  }
  for (double x : {3.5, 7.5}) {
    AddRegion(&w, 0, {x - 6 - 0.3, -1.1, 0.7}, {x - 6 + 0.3, -0.7, 0.8});
  }
  w.sim.obstacles.push_back(FloorBox(-1.8));
  // Down from 2.5 m above the pass, along the wreck's side, up again after it.
  w.start = Pose::FromXyzRpy(-4, 0, 2.5, 0, 0, 0);
  w.legs = {{Eigen::Vector3d(1, 0, 0), "descent"},
            {Eigen::Vector3d(11, 0, 0), "pass"},
            {Eigen::Vector3d(16, 0, 2.5), "ascent"}};
  w.description = "a 9 m hull on the floor: descent to it, a pass along its side, ascent after it";
  return w;
}

std::vector<std::string> WorldNames() { return {"pillars", "pillars_level", "shipwreck"}; }

bool MakeWorld(const std::string& name, SimWorld* world) {
  if (name == "pillars") {
    *world = PillarsWorld();
  } else if (name == "pillars_level") {
    *world = PillarsLevelWorld();
  } else if (name == "shipwreck") {
    *world = ShipwreckWorld();
  } else {
    return false;
  }
  return true;
}

}  // namespace aquavis::sim

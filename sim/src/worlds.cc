#include "aquavis/sim/worlds.h"

namespace aquavis::sim {
namespace {

// The floor box whose top face is at z = top, under the scene's extent.
Obstacle FloorBox(double top) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(6, 0, top - 0.5);
  return Obstacle::Box(pose, Eigen::Vector3d(40, 40, 1.0));
}

void AddRegion(SimWorld* w, std::size_t obstacle, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi) {
  w->sim.features.push_back({obstacle, Eigen::AlignedBox3d(lo, hi)});
  w->feature_centres.push_back(w->sim.obstacles[obstacle].pose * (0.5 * (lo + hi)));
}

}  // namespace

SimWorld PillarsWorld() {
  SimWorld w;
  w.plan = PillarsScene();
  w.plan.scene.feature_cloud.clear();
  w.sim.obstacles = w.plan.scene.obstacles;  // three cylinders, centred at z = 1.2
  for (std::size_t i = 0; i < w.sim.obstacles.size(); ++i) {
    // The built-in patch: +-50 degrees of arc towards -y, world z in [0.9, 1.5]; in the
    // cylinder's frame (centre at z = 1.2) the face region y < -0.4 cos 50 = -0.257.
    AddRegion(&w, i, {-0.32, -0.45, -0.3}, {0.32, -0.25, 0.3});
  }
  w.sim.obstacles.push_back(FloorBox(-1.6));
  return w;
}

SimWorld ShipwreckWorld() {
  SimWorld w;
  w.plan = ShipwreckScene();
  w.plan.scene.feature_cloud.clear();
  w.sim.obstacles = w.plan.scene.obstacles;  // hull (index 0), keel, deckhouse
  // The hull: centre (6, 3.4, -0.15), extents 9 x 2.4 x 1.5; its side facing the path is y = -1.2
  // in its frame, its deck z = 0.75.
  for (double x : {2.5, 4.5, 6.5, 8.5}) {
    AddRegion(&w, 0, {x - 6 - 0.3, -1.25, 0.25}, {x - 6 + 0.3, -1.15, 0.75});
  }
  for (double x : {3.5, 7.5}) {
    AddRegion(&w, 0, {x - 6 - 0.3, -1.1, 0.7}, {x - 6 + 0.3, -0.7, 0.8});
  }
  w.sim.obstacles.push_back(FloorBox(-1.8));
  return w;
}

bool MakeWorld(const std::string& name, SimWorld* world) {
  if (name == "pillars") {
    *world = PillarsWorld();
  } else if (name == "shipwreck") {
    *world = ShipwreckWorld();
  } else {
    return false;
  }
  return true;
}

}  // namespace aquavis::sim

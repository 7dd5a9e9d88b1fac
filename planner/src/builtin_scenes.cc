#include "aquavis/planner/builtin_scenes.h"

#include <cmath>
#include <cstdint>

namespace aquavis {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Tiny deterministic generator (SplitMix64): the same scene on every platform and library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  double Uniform(double lo, double hi) {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return lo + (hi - lo) * double(z >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t s_;
};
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

std::optional<BuiltinScene> MakeBuiltinScene(std::string_view name) {
  if (name == "pillars") return PillarsScene();
  return std::nullopt;
}

std::vector<std::string> BuiltinSceneNames() { return {"pillars"}; }

Trajectory StraightLine(const Pose& start, const Eigen::Vector3d& goal, int n) {
  Trajectory t;
  const Eigen::Vector3d d = goal - start.position;
  const double yaw = std::atan2(d.y(), d.x());
  const double pitch = -std::atan2(d.z(), std::hypot(d.x(), d.y()));
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? double(i) / double(n - 1) : 0.0;
    const Eigen::Vector3d p = start.position + s * d;
    t.push_back(Pose::FromXyzRpy(p.x(), p.y(), p.z(), 0.0, pitch, yaw));
  }
  return t;
}

}  // namespace aquavis

#include "aquavis/scenes/degraded_maps.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "aquavis/planner/rng.h"
#include "aquavis/scenes/hard_scenes.h"

namespace aquavis {

std::vector<MapDegradation> StandardDegradations() {
  std::vector<MapDegradation> d(6);
  d[0].name = "dense";
  d[1].name = "sparse";
  d[1].spacing = 0.12;
  d[2].name = "noise";
  d[2].noise_sigma = 0.03;
  d[3].name = "strays";
  d[3].stray_fraction = 0.0005;
  d[4].name = "holes";
  d[4].hole_fraction = 0.3;
  d[5].name = "combined";
  d[5].spacing = 0.12;
  d[5].noise_sigma = 0.02;
  d[5].hole_fraction = 0.3;
  d[5].stray_fraction = 0.001;
  return d;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Standard normal by Box-Muller on the portable generator.
double Normal(Rng* rng) {
  const double u = std::max(rng->Uniform(0, 1), 1e-300), v = rng->Uniform(0, 1);
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * kPi * v);
}

using Cell = std::array<std::int64_t, 3>;
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    return static_cast<std::size_t>((c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791));
  }
};

Cell CellOf(const Eigen::Vector3f& p, double edge) {
  return {static_cast<std::int64_t>(std::floor(p.x() / edge)),
          static_cast<std::int64_t>(std::floor(p.y() / edge)),
          static_cast<std::int64_t>(std::floor(p.z() / edge))};
}

// Removes spots of `diameter` centred on random samples until `fraction` of them are gone.
PointCloud CutHoles(const PointCloud& in, double fraction, double diameter, Rng* rng) {
  if (fraction <= 0 || in.empty()) return in;
  const double r = 0.5 * diameter;
  std::unordered_map<Cell, std::vector<std::size_t>, CellHash> grid;
  for (std::size_t i = 0; i < in.size(); ++i) grid[CellOf(in[i], r)].push_back(i);
  std::vector<char> gone(in.size(), 0);
  std::size_t removed = 0;
  const auto target = static_cast<std::size_t>(fraction * double(in.size()));
  while (removed < target) {
    const auto c =
        std::min(in.size() - 1, static_cast<std::size_t>(rng->Uniform(0, 1) * double(in.size())));
    const Cell k = CellOf(in[c], r);
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (!gone[j] && (in[j] - in[c]).norm() <= r) {
              gone[j] = 1;
              ++removed;
            }
          }
        }
      }
    }
  }
  PointCloud out;
  out.reserve(in.size() - removed);
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!gone[i]) out.push_back(in[i]);
  }
  return out;
}

void AddNoise(PointCloud* cloud, double sigma, Rng* rng) {
  if (sigma <= 0) return;
  for (Eigen::Vector3f& p : *cloud) {
    for (int a = 0; a < 3; ++a) p[a] += static_cast<float>(sigma * Normal(rng));
  }
}

void AddStrays(PointCloud* cloud, double fraction, Rng* rng) {
  if (fraction <= 0 || cloud->empty()) return;
  Eigen::Vector3f lo = cloud->front(), hi = cloud->front();
  for (const Eigen::Vector3f& p : *cloud) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= 1.0f;
  hi.array() += 1.0f;
  const auto n = static_cast<std::size_t>(std::ceil(fraction * double(cloud->size())));
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p;
    for (int a = 0; a < 3; ++a) p[a] = static_cast<float>(rng->Uniform(lo[a], hi[a]));
    cloud->push_back(p);
  }
}

}  // namespace

BuiltinScene DegradedCloudForm(const BuiltinScene& scene, const MapDegradation& d,
                               double voxel_size, std::uint64_t seed) {
  BuiltinScene b = scene;
  b.name += "." + d.name;
  b.scene.obstacles.clear();
  b.scene.voxel_size = voxel_size;
  PointCloud samples = scene.scene.obstacle_cloud;
  for (const Obstacle& o : scene.scene.obstacles) {
    const PointCloud pts = SampleSurface(o, d.spacing);
    samples.insert(samples.end(), pts.begin(), pts.end());
  }
  Rng rng(seed * 0x9e3779b97f4a7c15ULL + 26);
  samples = CutHoles(samples, d.hole_fraction, d.hole_diameter, &rng);
  AddNoise(&samples, d.noise_sigma, &rng);
  AddStrays(&samples, d.stray_fraction, &rng);
  b.scene.obstacle_cloud = std::move(samples);
  if (d.state_noise) b.scene.interpretation.noise_sigma = d.noise_sigma;
  return b;
}

}  // namespace aquavis

// Maps as a vehicle's sensor gives them (issue 26): a scene's exact primitives sampled as stereo
// VIO or a sonar would, with the sensor's spacing, noise, untextured holes and stray points, so
// that a plan against the map can be judged against the true surfaces. Deterministic per seed
// (SplitMix64, rng.h: the same cloud on every platform).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquavis/scenes/builtin_scenes.h"

namespace aquavis {

/// How a sensor degrades the map of a scene's primitives.
struct MapDegradation {
  std::string name = "dense";
  double spacing = 0.05;       ///< metres between surface samples (SampleSurface)
  double noise_sigma = 0;      ///< metres, Gaussian noise per coordinate of every sample
  double hole_fraction = 0;    ///< share of the samples removed in untextured spots, [0, 1)
  double hole_diameter = 0.5;  ///< metres across one spot
  double stray_fraction = 0;   ///< stray points added, as a share of the samples
  /// The map's request states the sensor's noise (Scene::interpretation.noise_sigma), as a user
  /// who knows the sensor would.
  bool state_noise = true;
};

/// The six rows: "dense" (5 cm samples), "sparse" (12 cm), "noise" (3 cm sigma on 5 cm),
/// "strays" (0.05 % on 5 cm), "holes" (0.5 m spots, 30 % of the surface, 5 cm), "combined"
/// (12 cm, 2 cm noise, the holes, 0.1 % strays).
std::vector<MapDegradation> StandardDegradations();

/// The scene with every primitive replaced by its degraded surface samples in obstacle_cloud
/// (voxel `voxel_size`); an existing obstacle cloud is degraded the same way (noise, holes,
/// strays); features unchanged. Strays are uniform in the samples' bounding box grown by 1 m.
/// Name suffixed ".<degradation name>".
BuiltinScene DegradedCloudForm(const BuiltinScene& scene, const MapDegradation& degradation,
                               double voxel_size, std::uint64_t seed);

}  // namespace aquavis

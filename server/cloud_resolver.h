// The clouds a request names by digest or by delta (types.proto, Scene), resolved against the
// worker's map cache; clouds sent with their digest are checked against it and kept.
//
//   obstacle_cloud + digest    the digest must be the bytes' SHA-256; the cloud is kept
//   digest alone               the cached cloud, or "obstacle_cloud" missing
//   obstacle_cloud_delta       the base's points outside every removed box, then the added
//                              points; kept under the result's SHA-256 (checked against
//                              obstacle_cloud_digest when given); base not held: missing
//   feature cloud              as the first two rows, with feature_cloud_digest
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "aquavis/convert/convert.h"
#include "aquavis/v1/types.pb.h"
#include "map_cache.h"

namespace aquavis::service {

struct CloudResolution {
  convert::ResolvedClouds clouds;    ///< null members: the request's own bytes, as sent
  std::vector<std::string> missing;  ///< fields to send again, e.g. "obstacle_cloud"
  int hits = 0;                      ///< clouds found by digest
  std::string obstacle_digest;       ///< of the obstacle cloud planned against, when named
};

/// True when the scene names a cloud by digest or delta (otherwise nothing is resolved).
bool NamesClouds(const v1::Scene& scene);

/// Errors: INVALID_ARGUMENT for a digest that is not its bytes' SHA-256 or added points that are
/// not finite (fields named), RESOURCE_EXHAUSTED for a delta whose result has more than
/// `max_points` points (0: no limit). The scene's reference fields must have passed
/// convert::CheckCloudReferences.
StatusOr<CloudResolution> ResolveClouds(const v1::Scene& scene, std::size_t max_points,
                                        MapCache* cache);

/// The SHA-256 of a cloud's wire bytes, from its points (12 bytes each, little-endian float32).
std::string PointsDigest(const PointCloud& points);

}  // namespace aquavis::service

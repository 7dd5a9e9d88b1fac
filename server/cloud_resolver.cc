#include "cloud_resolver.h"

#include <utility>

#include "aquavis/digest/sha256.h"
#include "aquavis/planner/cloud_delta.h"
#include "aquavis/planner/field_checks.h"

namespace aquavis::service {
namespace {

static_assert(sizeof(Eigen::Vector3f) == 12, "a point is three packed floats");
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the wire's floats are little-endian");

using Prepared = std::shared_ptr<const PreparedCloud>;

// The empty cloud's digest names a known content: never missing, never cached.
bool EmptyCloud(const std::string& digest) { return digest == convert::EmptyCloudDigest(); }

// A cloud sent with its digest: checked, then taken from the cache when held (its memos then
// serve this plan too) or prepared and kept.
StatusOr<Prepared> Sent(const std::string& field, const std::string& xyz, const std::string& digest,
                        MapCache* cache) {
  const std::string actual = digest::Sha256Bytes(xyz);
  if (actual != digest) {
    return Status::InvalidArgument(field + "_digest", "is not the SHA-256 of " + field + ".xyz (" +
                                                          digest::Hex(digest) + " given, " +
                                                          digest::Hex(actual) + " computed)");
  }
  if (Prepared held = cache->Find(digest)) return held;
  PointCloud points;
  AQUAVIS_RETURN_IF_ERROR(convert::DecodeCloud(field + ".xyz", xyz, &points));
  StatusOr<Prepared> made = PreparedCloud::Create(std::move(points), field);
  if (!made.ok()) return made.status();
  cache->Insert(digest, *made);
  return made;
}

// The cloud a delta describes, prepared and kept under its digest.
StatusOr<Prepared> Applied(const v1::Scene& scene, const PreparedCloud& base,
                           std::size_t max_points, MapCache* cache, std::string* digest_out) {
  const v1::CloudDelta& d = scene.obstacle_cloud_delta();
  const std::string field = "scene.obstacle_cloud_delta";
  CloudChange change;
  AQUAVIS_RETURN_IF_ERROR(
      convert::DecodeCloud(field + ".added.xyz", d.added().xyz(), &change.added));
  for (const v1::Box& b : d.removed()) {
    change.removed.emplace_back(convert::FromProto(b.min()), convert::FromProto(b.max()));
  }
  // The base's voxel counts carry over to the result (cloud_delta.h). Base and added points are
  // each within --max-points (held, and checked by the front end): the result is bounded before
  // its own check.
  StatusOr<Prepared> made = ApplyChange(base, change, field);
  if (!made.ok()) return made.status();
  const PointCloud& points = (*made)->points();
  if (max_points > 0 && points.size() > max_points) {
    return Status::ResourceExhausted(field + ": the cloud it describes has " +
                                     std::to_string(points.size()) +
                                     " points, more than the server's limit of " +
                                     std::to_string(max_points) + " (--max-points)");
  }
  *digest_out = PointsDigest(points);
  if (!scene.obstacle_cloud_digest().empty() && scene.obstacle_cloud_digest() != *digest_out) {
    return Status::InvalidArgument(
        "scene.obstacle_cloud_digest",
        "is not the SHA-256 of the cloud obstacle_cloud_delta describes (" +
            digest::Hex(scene.obstacle_cloud_digest()) + " given, " + digest::Hex(*digest_out) +
            " computed)");
  }
  if (Prepared held = cache->Find(*digest_out)) return held;
  cache->Insert(*digest_out, *made);
  return made;
}

// A cloud that may come with a digest: null when it comes plainly (no digest) or is the empty
// cloud; sent with its digest, checked and kept; by digest alone, held or missing.
StatusOr<Prepared> Named(const std::string& field, const v1::PointCloud& cloud,
                         const std::string& digest, MapCache* cache, CloudResolution* out) {
  if (digest.empty()) return Prepared();
  if (EmptyCloud(digest) && cloud.xyz().empty()) return Prepared();
  if (!cloud.xyz().empty()) return Sent("scene." + field, cloud.xyz(), digest, cache);
  Prepared held = cache->Find(digest);
  if (held) {
    ++out->hits;
  } else {
    out->missing.push_back(field);
  }
  return held;
}

// The obstacle cloud: null when it comes plainly (no digest), or missing.
StatusOr<Prepared> Obstacles(const v1::Scene& scene, std::size_t max_points, MapCache* cache,
                             CloudResolution* out) {
  if (scene.has_obstacle_cloud_delta()) {
    const Prepared base = cache->Find(scene.obstacle_cloud_delta().base_digest());
    if (!base) {
      out->missing.push_back("obstacle_cloud");
      return Prepared();
    }
    ++out->hits;
    return Applied(scene, *base, max_points, cache, &out->obstacle_digest);
  }
  const std::string& digest = scene.obstacle_cloud_digest();
  if (!digest.empty()) out->obstacle_digest = digest;
  return Named("obstacle_cloud", scene.obstacle_cloud(), digest, cache, out);
}

StatusOr<Prepared> Features(const v1::Scene& scene, MapCache* cache, CloudResolution* out) {
  return Named("feature_cloud", scene.feature_cloud(), scene.feature_cloud_digest(), cache, out);
}

}  // namespace

bool NamesClouds(const v1::Scene& scene) {
  return !scene.obstacle_cloud_digest().empty() || !scene.feature_cloud_digest().empty() ||
         scene.has_obstacle_cloud_delta();
}

std::string PointsDigest(const PointCloud& points) {
  return digest::Sha256Bytes(
      {reinterpret_cast<const char*>(points.data()), points.size() * sizeof(Eigen::Vector3f)});
}

StatusOr<CloudResolution> ResolveClouds(const v1::Scene& scene, std::size_t max_points,
                                        MapCache* cache) {
  CloudResolution out;
  StatusOr<Prepared> obstacles = Obstacles(scene, max_points, cache, &out);
  if (!obstacles.ok()) return obstacles.status();
  StatusOr<Prepared> features = Features(scene, cache, &out);
  if (!features.ok()) return features.status();
  out.clouds.obstacles = *obstacles;
  out.clouds.features = *features;
  return out;
}

}  // namespace aquavis::service

// gRPC metadata of the aquavis.v1 contract, beside the messages (planner_service.proto).
#pragma once

namespace aquavis::v1 {

/// Initial-metadata (response header) key on every PlannerService reply: the version of the server
/// that answered, e.g. "0.1.0+054e5ea1b2c3" (`aquavis-server --version`), so that a client can log
/// which build planned. Set before any work, so errors carry it too.
inline constexpr char kServerVersionHeader[] = "aquavis-server-version";

/// Trailing-metadata key on a NOT_FOUND answer: the request named a cloud by digest that this
/// server does not hold. The value lists the fields to send again with their digests,
/// comma-separated: "obstacle_cloud", "feature_cloud" (types.proto, Scene).
inline constexpr char kMissingCloudsTrailer[] = "aquavis-missing-clouds";

}  // namespace aquavis::v1

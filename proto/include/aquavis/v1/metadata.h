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

/// Trailing-metadata key on every PlannerService answer of a ready server, refusals included:
/// its load as it answered, "ADMITTED/CAPACITY/WORKERS" in decimal, e.g. "3/8/2": ADMITTED the
/// calls it holds (solving or waiting for a worker; not this one), CAPACITY how many it admits at
/// once (workers + queue), WORKERS how many it solves at once. A client balancing over servers
/// may prefer the one where a call would wait least (client/include/aquavis/client/
/// load_balancer.h); a hint, not a promise.
inline constexpr char kLoadTrailer[] = "aquavis-load";

}  // namespace aquavis::v1

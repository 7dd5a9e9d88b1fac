// gRPC metadata of the aquavis.v1 contract, beside the messages (planner_service.proto).
#pragma once

namespace aquavis::v1 {

/// Initial-metadata (response header) key on every PlannerService reply: the version of the server
/// that answered, e.g. "0.1.0+054e5ea1b2c3" (`aquavis-server --version`), so that a client can log
/// which build planned. Set before any work, so errors carry it too.
inline constexpr char kServerVersionHeader[] = "aquavis-server-version";

}  // namespace aquavis::v1

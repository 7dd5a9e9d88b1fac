// aquavis::client — a small C++ client of aquavis.v1.PlannerService over gRPC.
//
// One Client talks to one or several servers. Several addresses are balanced either with gRPC's
// own round_robin policy over one channel (the default), calls that fail with UNAVAILABLE (a
// server down or draining) retried with backoff on the next server; or by load
// (Balancing::kPowerOfTwo, load_balancer.h): a channel per server, each call to the less loaded
// of two servers drawn at random (calls in flight from this client, recent refusals), and a call
// refused as full (RESOURCE_EXHAUSTED) or unreachable tried once more on the other, within its
// deadline (plans are idempotent: the server is stateless). Every call has a deadline:
// ClientOptions::deadline unless given.
// The raw protobuf messages are the API (see proto/aquavis/v1/*.proto); Decode() turns a
// PlanResponse into Eigen types, and ReplanningSession (replanning_session.h) keeps the
// objective memory between plans.
#pragma once

#include <grpcpp/grpcpp.h>

#include <Eigen/Geometry>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aquavis/client/load_balancer.h"
#include "aquavis/v1/planner_service.grpc.pb.h"

namespace aquavis::client {

/// How a client with several servers spreads its calls.
enum class Balancing {
  kRoundRobin,  ///< gRPC's round_robin: in turn, whatever each server's load
  kPowerOfTwo,  ///< the less loaded of two random servers (load_balancer.h)
};

/// "round_robin", "power_of_two"; and back (false for another name).
const char* ToString(Balancing b);
bool ParseBalancing(const std::string& name, Balancing* out);

struct ClientOptions {
  /// host:port of each server; more than one: balanced by `balancing`. IP literals or names.
  std::vector<std::string> servers = {"127.0.0.1:50051"};
  Balancing balancing = Balancing::kRoundRobin;
  /// kPowerOfTwo: also use the servers' load hints (v1::kLoadTrailer) beside this client's own
  /// counts (load_balancer.h). Off by default: with two clients sharing two servers they did not
  /// lower the refusals the servers counted (docs/benchmarks.md, "Load hints").
  bool load_hints = false;
  double deadline = 30.0;        ///< seconds per call unless a call says otherwise, > 0
  int max_attempts = 3;          ///< attempts per call for UNAVAILABLE, in [1, 5] (1: no retry)
  double initial_backoff = 0.1;  ///< seconds before the first retry, > 0
  double max_backoff = 1.0;      ///< seconds, >= initial_backoff
  /// TLS: on when ca_file is set (the CA that signed the servers' certificates). cert_file and
  /// key_file add a client certificate (mTLS). server_name overrides the name checked against
  /// the server certificate (e.g. "localhost" when connecting to 127.0.0.1).
  std::string ca_file, cert_file, key_file, server_name;
  int max_message_bytes = 64 << 20;  ///< largest request or response, bytes

  /// OK when valid, else INVALID_ARGUMENT with "<field>: <reason>" (the planner's convention in
  /// the client's own status type: the client library includes no planner header).
  grpc::Status Validate() const;
};

/// A PlanResponse in Eigen types (the raw message stays available).
struct Plan {
  std::string outcome;  ///< e.g. "CONVERGED"; see PlanResponse.Outcome
  bool safe = false;    ///< a trajectory came back (CONVERGED*, *_SAFE)
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> times;
  struct Waypoint {
    Eigen::Vector3d position;
    double roll = 0;
  };
  std::vector<Waypoint> waypoints;
  double m = 0, path_length = 0, min_clearance = 0;
  v1::PlanResponse raw;
};

/// A cloud and its SHA-256 (types.proto, Scene: "a map sent once"), computed once, so that
/// replans over an unchanged map send 32 bytes instead of the map.
class DigestedCloud {
 public:
  /// `xyz`: packed little-endian float32 triples (PointCloud.xyz).
  explicit DigestedCloud(std::string xyz);
  static std::shared_ptr<const DigestedCloud> FromPoints(
      const std::vector<Eigen::Vector3f>& points);
  const std::string& xyz() const { return xyz_; }
  const std::string& digest() const { return digest_; }  ///< 32 raw bytes
  /// True when `points` pack to exactly these bytes (a cheap test before hashing again).
  bool Same(const std::vector<Eigen::Vector3f>& points) const;

 private:
  std::string xyz_, digest_;
};

/// The clouds of a call named by digest (null: as the request carries them).
struct CloudsByDigest {
  std::shared_ptr<const DigestedCloud> obstacles;
  std::shared_ptr<const DigestedCloud> features;
  /// Send the clouds' bytes with their digests on the first attempt: for clouds no server can
  /// hold yet (a map that just changed), which would only cost a NOT_FOUND round trip by digest.
  bool with_bytes = false;
};

/// What a call learnt besides its response: which server answered it.
struct CallInfo {
  /// The server's "aquavis-server-version" header (aquavis/v1/metadata.h), e.g.
  /// "0.1.0+054e5ea1b2c3"; "" when the call never reached a server (or an older one).
  std::string server_version;
  std::string peer;  ///< the address that answered, e.g. "ipv4:127.0.0.1:50051"; "" if none
  /// Plan with CloudsByDigest: the fields the server asked for and the client sent again ("" when
  /// the server held every cloud), e.g. "obstacle_cloud".
  std::string resent;
};

class Client {
 public:
  /// Null with `status` INVALID_ARGUMENT ("<field>: <reason>") when the options are invalid or a
  /// TLS file cannot be read; OK otherwise.
  static std::unique_ptr<Client> Create(const ClientOptions& options, grpc::Status* status);

  /// `info`, when given, is filled in whatever the status.
  grpc::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response,
                    std::optional<double> deadline = std::nullopt, CallInfo* info = nullptr);
  /// Plan with clouds by digest: the request's scene gets the clouds' digests without their bytes
  /// (a delta in the request is kept, checked against clouds.obstacles' digest). A server that
  /// does not hold a cloud answers NOT_FOUND naming it; the client then sends the request again,
  /// once, with those clouds' bytes and digests (a delta replaced by the full cloud), within the
  /// same deadline. The answer is the one the request with the clouds would get.
  grpc::Status Plan(const v1::PlanRequest& request, const CloudsByDigest& clouds,
                    v1::PlanResponse* response, std::optional<double> deadline = std::nullopt,
                    CallInfo* info = nullptr);
  grpc::Status ExtractObjectives(const v1::ExtractObjectivesRequest& request,
                                 v1::ExtractObjectivesResponse* response,
                                 std::optional<double> deadline = std::nullopt,
                                 CallInfo* info = nullptr);
  grpc::Status EvaluateTrajectory(const v1::EvaluateTrajectoryRequest& request,
                                  v1::EvaluateTrajectoryResponse* response,
                                  std::optional<double> deadline = std::nullopt,
                                  CallInfo* info = nullptr);
  /// grpc.health.v1 Check: `status` becomes "SERVING", "NOT_SERVING", ...
  grpc::Status Health(std::string* status, const std::string& service = "",
                      std::optional<double> deadline = std::nullopt);

  static aquavis::client::Plan Decode(const v1::PlanResponse& response);
  /// The channel (with kPowerOfTwo: the first server's; channels() has them all).
  const std::shared_ptr<grpc::Channel>& channel() const { return backends_.front().channel; }
  /// One channel, or one per server with kPowerOfTwo.
  std::vector<std::shared_ptr<grpc::Channel>> channels() const;
  const ClientOptions& options() const { return options_; }

 private:
  struct Backend {
    std::shared_ptr<grpc::Channel> channel;
    std::unique_ptr<v1::PlannerService::Stub> stub;
  };
  /// One attempt of a call: the RPC on `backend` with `ctx` (its deadline set).
  using Attempt = std::function<grpc::Status(Backend& backend, grpc::ClientContext* ctx)>;

  Client(ClientOptions options, std::vector<std::shared_ptr<grpc::Channel>> channels);
  /// Runs `attempt` until `until` on the backend the balancing chooses (with kPowerOfTwo, once
  /// more on the fallback after RESOURCE_EXHAUSTED or UNAVAILABLE); fills `info`.
  grpc::Status Invoke(std::chrono::system_clock::time_point until, CallInfo* info,
                      const Attempt& attempt);
  std::chrono::system_clock::time_point Until(std::optional<double> deadline) const;

  ClientOptions options_;
  std::vector<Backend> backends_;
  std::unique_ptr<LoadBalancer> balancer_;  ///< kPowerOfTwo with several servers only
};

}  // namespace aquavis::client

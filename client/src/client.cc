#include "aquavis/client/client.h"

#include <arpa/inet.h>
#include <grpcpp/security/credentials.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "aquavis/digest/sha256.h"
#include "aquavis/v1/eigen_conversions.h"
#include "aquavis/v1/metadata.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace aquavis::client {
namespace {

bool ReadFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

bool IsIpv4(const std::string& host) {
  in_addr a;
  return ::inet_pton(AF_INET, host.c_str(), &a) == 1;
}

// One target for all servers: "ipv4:a:p,b:q" for IP literals (gRPC's static list), else
// "dns:///host:port" for a single name (several names: the first resolves them all).
std::string Target(const std::vector<std::string>& servers) {
  bool all_ip = true;
  for (const std::string& s : servers) all_ip = all_ip && IsIpv4(s.substr(0, s.rfind(':')));
  if (servers.size() == 1 && !all_ip) return "dns:///" + servers[0];
  std::string t = all_ip ? "ipv4:" : "dns:///";
  for (std::size_t i = 0; i < servers.size(); ++i) t += (i ? "," : "") + servers[i];
  return t;
}

// The server's load hint, if its answer carried one (v1::kLoadTrailer), to the balancer.
void Hint(const grpc::ClientContext& ctx, std::size_t server, LoadBalancer* balancer) {
  const auto& trailers = ctx.GetServerTrailingMetadata();
  const auto it = trailers.find(v1::kLoadTrailer);
  if (it == trailers.end()) return;
  if (const auto hint =
          LoadBalancer::ParseHint(std::string(it->second.data(), it->second.size()))) {
    balancer->Report(server, *hint);
  }
}

void Fill(const grpc::ClientContext& ctx, CallInfo* info) {
  if (info == nullptr) return;
  const auto& headers = ctx.GetServerInitialMetadata();
  const auto it = headers.find(v1::kServerVersionHeader);
  info->server_version =
      it == headers.end() ? "" : std::string(it->second.data(), it->second.size());
  info->peer = ctx.peer();
}

std::string Seconds(double s) {
  std::ostringstream os;
  os << s << "s";
  return os.str();
}

}  // namespace

const char* ToString(Balancing b) {
  return b == Balancing::kPowerOfTwo ? "power_of_two" : "round_robin";
}

bool ParseBalancing(const std::string& name, Balancing* out) {
  if (name == "round_robin") {
    *out = Balancing::kRoundRobin;
  } else if (name == "power_of_two") {
    *out = Balancing::kPowerOfTwo;
  } else {
    return false;
  }
  return true;
}

grpc::Status ClientOptions::Validate() const {
  const auto invalid = [](const std::string& m) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, m);
  };
  if (servers.empty()) return invalid("servers: at least one host:port");
  for (std::size_t i = 0; i < servers.size(); ++i) {
    const std::size_t colon = servers[i].rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == servers[i].size()) {
      return invalid("servers[" + std::to_string(i) + "]: expected host:port, got '" + servers[i] +
                     "'");
    }
  }
  if (!(deadline > 0)) return invalid("deadline: must be > 0 seconds");
  if (max_attempts < 1 || max_attempts > 5) return invalid("max_attempts: must be in [1, 5]");
  if (!(initial_backoff > 0) || !(max_backoff >= initial_backoff)) {
    return invalid("initial_backoff, max_backoff: need 0 < initial_backoff <= max_backoff");
  }
  if ((!cert_file.empty() || !key_file.empty()) && ca_file.empty()) {
    return invalid("ca_file: a client certificate needs TLS (set ca_file)");
  }
  if (cert_file.empty() != key_file.empty()) return invalid("cert_file, key_file: go together");
  return grpc::Status::OK;
}

std::unique_ptr<Client> Client::Create(const ClientOptions& o, grpc::Status* status) {
  *status = o.Validate();
  if (!status->ok()) return nullptr;
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  grpc::ChannelArguments args;
  if (!o.ca_file.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!ReadFile(o.ca_file, &ssl.pem_root_certs)) {
      *status = {grpc::StatusCode::INVALID_ARGUMENT, "ca_file: cannot read '" + o.ca_file + "'"};
      return nullptr;
    }
    if (!o.cert_file.empty() && (!ReadFile(o.cert_file, &ssl.pem_cert_chain) ||
                                 !ReadFile(o.key_file, &ssl.pem_private_key))) {
      *status = {grpc::StatusCode::INVALID_ARGUMENT,
                 "cert_file, key_file: cannot read '" + o.cert_file + "' or '" + o.key_file + "'"};
      return nullptr;
    }
    creds = grpc::SslCredentials(ssl);
    if (!o.server_name.empty()) args.SetSslTargetNameOverride(o.server_name);
  }
  // round_robin across the servers of one channel (one server per channel with kPowerOfTwo);
  // UNAVAILABLE retried with backoff (within each deadline).
  std::ostringstream config;
  config << R"({"loadBalancingConfig":[{"round_robin":{}}],"methodConfig":[{"name":[{"service":")"
         << v1::PlannerService::service_full_name() << R"("},{"service":"grpc.health.v1.Health"}])";
  if (o.max_attempts > 1) {
    config << R"(,"retryPolicy":{"maxAttempts":)" << o.max_attempts << R"(,"initialBackoff":")"
           << Seconds(o.initial_backoff) << R"(","maxBackoff":")" << Seconds(o.max_backoff)
           << R"(","backoffMultiplier":2,"retryableStatusCodes":["UNAVAILABLE"]})";
  }
  config << "}]}";
  args.SetServiceConfigJSON(config.str());
  args.SetInt(GRPC_ARG_ENABLE_RETRIES, o.max_attempts > 1 ? 1 : 0);
  args.SetMaxReceiveMessageSize(o.max_message_bytes);
  args.SetMaxSendMessageSize(o.max_message_bytes);
  // Retries buffer the request: allow cloud-sized ones.
  args.SetInt(GRPC_ARG_PER_RPC_RETRY_BUFFER_SIZE, o.max_message_bytes);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  std::vector<std::shared_ptr<grpc::Channel>> channels;
  if (o.balancing == Balancing::kPowerOfTwo && o.servers.size() > 1) {
    // Separate channels need separate subchannel pools to count as separate connections.
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    for (const std::string& s : o.servers) {
      channels.push_back(grpc::CreateCustomChannel(Target({s}), creds, args));
    }
  } else {
    channels.push_back(grpc::CreateCustomChannel(Target(o.servers), creds, args));
  }
  return std::unique_ptr<Client>(new Client(o, std::move(channels)));
}

Client::Client(ClientOptions options, std::vector<std::shared_ptr<grpc::Channel>> channels)
    : options_(std::move(options)) {
  for (auto& c : channels) {
    Backend b;
    b.stub = v1::PlannerService::NewStub(c);
    b.channel = std::move(c);
    backends_.push_back(std::move(b));
  }
  if (backends_.size() > 1) {
    LoadBalancerOptions lb;
    if (!options_.load_hints) lb.hint_memory = 0;
    balancer_ = std::make_unique<LoadBalancer>(backends_.size(), lb);
  }
}

std::vector<std::shared_ptr<grpc::Channel>> Client::channels() const {
  std::vector<std::shared_ptr<grpc::Channel>> out;
  for (const Backend& b : backends_) out.push_back(b.channel);
  return out;
}

std::chrono::system_clock::time_point Client::Until(std::optional<double> deadline) const {
  return std::chrono::system_clock::now() +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(
             std::chrono::duration<double>(deadline.value_or(options_.deadline)));
}

grpc::Status Client::Invoke(std::chrono::system_clock::time_point until, CallInfo* info,
                            const Attempt& attempt) {
  if (!balancer_) {
    grpc::ClientContext ctx;
    ctx.set_deadline(until);
    grpc::Status st = attempt(backends_.front(), &ctx);
    Fill(ctx, info);
    return st;
  }
  // One attempt on `server`, counted in flight by the caller: its status, info and load hint.
  auto once = [&](std::size_t server) {
    grpc::ClientContext ctx;
    ctx.set_deadline(until);
    grpc::Status st = attempt(backends_[server], &ctx);
    Fill(ctx, info);
    Hint(ctx, server, balancer_.get());
    balancer_->Done(server, st.error_code());
    return st;
  };
  for (std::size_t i = 0; i < backends_.size(); ++i) {  // as round_robin, around dead servers
    balancer_->SetReachable(i,
                            backends_[i].channel->GetState(true) != GRPC_CHANNEL_TRANSIENT_FAILURE);
  }
  const LoadBalancer::Choice c = balancer_->Pick();
  grpc::Status st = once(c.server);
  if (!LoadBalancer::FallsBack(st.error_code()) || c.fallback == c.server ||
      std::chrono::system_clock::now() >= until)
    return st;
  balancer_->Begin(c.fallback);
  return once(c.fallback);
}

grpc::Status Client::Plan(const v1::PlanRequest& request, v1::PlanResponse* response,
                          std::optional<double> deadline, CallInfo* info) {
  return Invoke(Until(deadline), info, [&](Backend& b, grpc::ClientContext* ctx) {
    return b.stub->Plan(ctx, request, response);
  });
}

DigestedCloud::DigestedCloud(std::string xyz)
    : xyz_(std::move(xyz)), digest_(digest::Sha256Bytes(xyz_)) {}

std::shared_ptr<const DigestedCloud> DigestedCloud::FromPoints(
    const std::vector<Eigen::Vector3f>& points) {
  return std::make_shared<const DigestedCloud>(v1::PackCloud(points));
}

bool DigestedCloud::Same(const std::vector<Eigen::Vector3f>& points) const {
  static_assert(sizeof(Eigen::Vector3f) == 12, "a point is three packed floats");
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the wire's floats are little-endian");
  return points.size() * 12 == xyz_.size() &&
         (points.empty() || std::memcmp(points.data(), xyz_.data(), xyz_.size()) == 0);
}

namespace {

// The fields a NOT_FOUND answer asks for (aquavis/v1/metadata.h), or none.
std::vector<std::string> MissingClouds(const grpc::ClientContext& ctx, const grpc::Status& st) {
  std::vector<std::string> out;
  if (st.error_code() != grpc::StatusCode::NOT_FOUND) return out;
  const auto& trailers = ctx.GetServerTrailingMetadata();
  const auto it = trailers.find(v1::kMissingCloudsTrailer);
  if (it == trailers.end()) return out;
  std::stringstream list(std::string(it->second.data(), it->second.size()));
  for (std::string f; std::getline(list, f, ',');) out.push_back(f);
  return out;
}

}  // namespace

grpc::Status Client::Plan(const v1::PlanRequest& request, const CloudsByDigest& clouds,
                          v1::PlanResponse* response, std::optional<double> deadline,
                          CallInfo* info) {
  const auto until = Until(deadline);
  if (info != nullptr) info->resent.clear();
  v1::PlanRequest req = request;
  v1::Scene* scene = req.mutable_scene();
  if (clouds.obstacles) {
    scene->set_obstacle_cloud_digest(clouds.obstacles->digest());
    if (clouds.with_bytes) {
      scene->clear_obstacle_cloud_delta();
      scene->mutable_obstacle_cloud()->set_xyz(clouds.obstacles->xyz());
    }
  }
  if (clouds.features) {
    scene->set_feature_cloud_digest(clouds.features->digest());
    scene->clear_feature_cloud();
    if (clouds.with_bytes) scene->mutable_feature_cloud()->set_xyz(clouds.features->xyz());
  }
  grpc::Status st;
  std::vector<std::string> missing;
  st = Invoke(until, info, [&](Backend& b, grpc::ClientContext* ctx) {
    grpc::Status s = b.stub->Plan(ctx, req, response);
    missing = MissingClouds(*ctx, s);
    return s;
  });
  if (missing.empty()) return st;
  std::string resent;
  for (const std::string& field : missing) {
    if (field == "obstacle_cloud" && clouds.obstacles) {
      scene->clear_obstacle_cloud_delta();
      scene->mutable_obstacle_cloud()->set_xyz(clouds.obstacles->xyz());
    } else if (field == "feature_cloud" && clouds.features) {
      scene->mutable_feature_cloud()->set_xyz(clouds.features->xyz());
    } else {
      return st;  // a cloud this call cannot send: the server's answer stands
    }
    resent += (resent.empty() ? "" : ",") + field;
  }
  st = Invoke(until, info, [&](Backend& b, grpc::ClientContext* ctx) {
    return b.stub->Plan(ctx, req, response);
  });
  if (info != nullptr) info->resent = resent;
  return st;
}

grpc::Status Client::ExtractObjectives(const v1::ExtractObjectivesRequest& request,
                                       v1::ExtractObjectivesResponse* response,
                                       std::optional<double> deadline, CallInfo* info) {
  return Invoke(Until(deadline), info, [&](Backend& b, grpc::ClientContext* ctx) {
    return b.stub->ExtractObjectives(ctx, request, response);
  });
}

grpc::Status Client::EvaluateTrajectory(const v1::EvaluateTrajectoryRequest& request,
                                        v1::EvaluateTrajectoryResponse* response,
                                        std::optional<double> deadline, CallInfo* info) {
  return Invoke(Until(deadline), info, [&](Backend& b, grpc::ClientContext* ctx) {
    return b.stub->EvaluateTrajectory(ctx, request, response);
  });
}

grpc::Status Client::Health(std::string* status, const std::string& service,
                            std::optional<double> deadline) {
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  grpc::Status st = Invoke(Until(deadline), nullptr, [&](Backend& b, grpc::ClientContext* ctx) {
    return grpc::health::v1::Health::NewStub(b.channel)->Check(ctx, req, &resp);
  });
  if (st.ok()) *status = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(resp.status());
  return st;
}

aquavis::client::Plan Client::Decode(const v1::PlanResponse& r) {
  aquavis::client::Plan p;
  p.outcome = v1::PlanResponse::Outcome_Name(r.outcome());
  p.safe = r.trajectory_size() > 0;
  for (const v1::TimedPose& t : r.trajectory()) {
    p.poses.push_back(v1::ToIsometry(t.pose()));
    p.times.push_back(t.time());
  }
  for (const v1::Waypoint& w : r.waypoints())
    p.waypoints.push_back({v1::ToEigen(w.position()), w.roll()});
  p.m = r.metrics().m();
  p.path_length = r.metrics().path_length();
  p.min_clearance = r.metrics().min_segment_clearance();
  p.raw = r;
  return p;
}

}  // namespace aquavis::client

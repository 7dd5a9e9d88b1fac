// aquavis-server: the gRPC front end (callback API) plus a pool of solver worker processes,
// Prometheus metrics on their own port, health and reflection, graceful shutdown.
//
// Signals: SIGTERM and SIGINT are blocked in every thread and taken by one sigwait thread (gRPC
// 1.51 aborts if Server::Shutdown runs in a signal handler). On the first one: health goes
// NOT_SERVING, new calls are refused, in-flight calls get --grace seconds to finish, the rest are
// cancelled (their solves stop within an Ipopt iteration), the workers are closed, exit 0.
#include <arpa/inet.h>
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <malloc.h>
#include <netinet/in.h>
#include <prometheus/exposer.h>
#include <signal.h>
#include <sys/socket.h>

#include <unistd.h>
#include <csignal>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aquavis/program/build_info.h"
#include "authz_policy.h"
#include "metrics.h"
#include "planner_service.h"
#include "request_log.h"
#include "server_options.h"
#include "worker.h"
#include "worker_pool.h"

namespace {

using aquavis::service::Log;
using aquavis::service::LogLevel;

bool ReadFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

int Fail(const std::string& message, int code = 2) {
  std::fprintf(stderr, "aquavis-server: %s\n", message.c_str());
  return code;
}

std::shared_ptr<grpc::ServerCredentials> Credentials(const aquavis::service::ServerOptions& o,
                                                     std::string* error) {
  if (o.tls_cert.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl(
      o.tls_client_ca.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                              : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  if (!ReadFile(o.tls_key, &pair.private_key) || !ReadFile(o.tls_cert, &pair.cert_chain)) {
    *error = "cannot read --tls-cert or --tls-key";
    return nullptr;
  }
  ssl.pem_key_cert_pairs.push_back(pair);
  if (!o.tls_client_ca.empty() && !ReadFile(o.tls_client_ca, &ssl.pem_root_certs)) {
    *error = "cannot read --tls-client-ca";
    return nullptr;
  }
  return grpc::SslServerCredentials(ssl);
}

int Millis(double seconds) {
  return static_cast<int>(std::min(seconds * 1000.0, double(std::numeric_limits<int>::max())));
}

// Keepalive enforcement, connection age and the per-connection stream cap (server_options.h).
void ApplyConnectionLimits(const aquavis::service::ServerOptions& o, grpc::ServerBuilder* b) {
  b->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, Millis(o.keepalive_time));
  b->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, Millis(o.keepalive_timeout));
  b->AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                        Millis(o.min_ping_interval));
  b->AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, 2);
  // Clients may ping idle connections (as the interval allows): a vehicle's replanning client
  // keeps its connection warm between plans.
  b->AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  if (o.max_connection_age > 0) {
    b->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, Millis(o.max_connection_age));
    b->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, Millis(o.max_connection_age_grace));
  }
  b->AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, o.max_concurrent_streams);
}

}  // namespace

namespace {

// prometheus-cpp's Exposer destructor stops civetweb, whose listener thread only sees the stop
// flag when its poll() times out: up to about 2 s, longer than a prompt shutdown allows. A
// connection to the listening port wakes it at once, so destroy the exposer on a thread and
// knock on the port until it is gone. `address` is the --metrics-address the exposer listens on.
void StopExposer(std::unique_ptr<prometheus::Exposer> exposer, const std::string& address,
                 int port) {
  if (!exposer) return;
  std::string host = address.substr(0, address.rfind(':'));
  if (host.empty() || host == "0.0.0.0" || host == "*") host = "127.0.0.1";
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (port <= 0 || inet_pton(AF_INET, host.c_str(), &to.sin_addr) != 1) {
    exposer.reset();  // not an IPv4 listener we can reach: wait for civetweb's own timeout
    return;
  }
  std::atomic<bool> done{false};
  std::thread stopper([&] {
    exposer.reset();
    done = true;
  });
  while (!done) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd >= 0) {
      (void)::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      ::close(fd);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stopper.join();
}

}  // namespace

namespace {

// The same binary as a solver worker: `--worker FRONT_END_PID MEMORY_LIMIT CACHE_BYTES`. The front
// end has closed our pipe: exit at once (frames are written unbuffered), so that a draining server
// is not kept waiting by static destructors or a sanitizer's exit checks.
// Once read, the arguments are blanked in place, so that the process table shows argv[0] alone:
// "aquavis-server: worker 0" (the pool names it, worker_pool.cc) in ps, top -c and htop.
[[noreturn]] void RunAsWorker(const std::vector<std::string>& args, int argc, char** argv) {
  const long front_end = args.size() > 1 ? std::strtol(args[1].c_str(), nullptr, 10) : 0;
  const long memory = args.size() > 2 ? std::strtol(args[2].c_str(), nullptr, 10) : 0;
  const long cache = args.size() > 3 ? std::strtol(args[3].c_str(), nullptr, 10) : 0;
  for (int i = 1; i < argc; ++i) std::memset(argv[i], 0, std::strlen(argv[i]));
  std::_Exit(aquavis::service::RunWorker(0, 1, front_end, memory,
                                         static_cast<std::size_t>(std::max(0L, cache))));
}

void LogStart() {
  const aquavis::program::BuildInfo& b = aquavis::program::GetBuildInfo();
  Log(LogLevel::kInfo, "aquavis-server " + aquavis::program::VersionTag() + " starting (gRPC " +
                           b.grpc + ", protobuf " + b.protobuf + ", Ipopt " + b.ipopt + ", FCL " +
                           b.fcl + ", PCL " + b.pcl + ")");
}

// The metrics endpoint (none with --metrics-address off); null with `error` when it cannot listen.
std::unique_ptr<prometheus::Exposer> StartExposer(const aquavis::service::ServerOptions& opt,
                                                  aquavis::service::Metrics* metrics, int* port,
                                                  std::string* error) {
  *port = 0;
  if (opt.metrics_address == "off") return nullptr;
  std::unique_ptr<prometheus::Exposer> exposer;
  try {
    exposer = std::make_unique<prometheus::Exposer>(opt.metrics_address);
  } catch (const std::exception& e) {
    *error = "--metrics-address " + opt.metrics_address + ": cannot listen (" + e.what() +
             "); is the port taken?";
    return nullptr;
  }
  exposer->RegisterCollectable(metrics->registry());
  const std::vector<int> ports = exposer->GetListeningPorts();
  *port = ports.empty() ? 0 : ports[0];
  return exposer;
}

aquavis::service::PoolOptions PoolOptionsOf(const aquavis::service::ServerOptions& opt) {
  aquavis::service::PoolOptions p;
  p.workers = opt.workers;
  p.queue = opt.queue;
  p.hang_margin = opt.worker_hang_margin;
  p.unbudgeted_limit = opt.max_budget;
  p.max_points = static_cast<std::size_t>(opt.max_points);
  p.max_voxels = static_cast<std::size_t>(opt.max_voxels);
  p.executable = "/proc/self/exe";
  p.args = {"aquavis-server", "--worker", std::to_string(::getpid()),
            std::to_string(opt.worker_memory_limit), std::to_string(opt.map_cache_bytes)};
  return p;
}

aquavis::convert::Limits LimitsOf(const aquavis::service::ServerOptions& opt) {
  aquavis::convert::Limits l;
  l.max_points = static_cast<std::size_t>(opt.max_points);
  l.default_budget = opt.default_budget;
  l.max_budget = opt.max_budget;
  l.max_triangles = static_cast<std::size_t>(opt.max_triangles);
  l.max_voxels = static_cast<std::size_t>(opt.max_voxels);
  l.max_objectives = static_cast<std::size_t>(opt.max_objectives);
  l.max_trajectory_states = static_cast<std::size_t>(opt.max_trajectory_states);
  return l;
}

// --port-file, written atomically (a rename) once both ports are known.
bool WritePortFile(const std::string& path, int port, int metrics_port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "grpc_port " << port << "\nmetrics_port " << metrics_port << "\n";
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

std::unique_ptr<grpc::Server> BuildServer(const aquavis::service::ServerOptions& opt,
                                          std::shared_ptr<grpc::ServerCredentials> creds,
                                          grpc::Service* service, int* port) {
  grpc::EnableDefaultHealthCheckService(true);
  if (opt.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(opt.listen, std::move(creds), port);
  builder.SetMaxReceiveMessageSize(opt.max_message_bytes);  // after decompression too
  builder.SetMaxSendMessageSize(opt.max_message_bytes);
  ApplyConnectionLimits(opt, &builder);
  builder.RegisterService(service);
  return builder.BuildAndStart();
}

// Waits for SIGTERM or SIGINT (blocked in every thread: sigwait, never a handler, since gRPC's
// Shutdown must not run in one), then drains for --grace.
void DrainOnSignal(const sigset_t& stop_signals, const aquavis::service::ServerOptions& opt,
                   grpc::Server* server, aquavis::service::PlannerServiceImpl* service) {
  int sig = 0;
  sigwait(&stop_signals, &sig);
  Log(LogLevel::kInfo, std::string("received ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") +
                           "; draining for up to " + std::to_string(opt.grace) + " s");
  server->GetHealthCheckService()->SetServingStatus(false);
  service->SetDraining(true);
  server->Shutdown(std::chrono::system_clock::now() +
                   std::chrono::duration_cast<std::chrono::system_clock::duration>(
                       std::chrono::duration<double>(opt.grace)));
}

}  // namespace

int main(int argc, char** argv) {
  // Requests carry clouds of up to tens of MB. With glibc's defaults every such buffer is a fresh
  // mmap whose pages fault in one by one (expensive on VMs); kept in the heap, they are reused.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "--worker") RunAsWorker(args, argc, argv);
  aquavis::service::ServerOptions opt;
  const aquavis::program::FlagTable flags = aquavis::service::ServerOptions::Flags(&opt);
  flags.ParseOrExit(argc, argv);  // --help, --version and bad flags exit here
  if (aquavis::Status s = opt.Finish(); !s.ok()) flags.Fail(s.message());

  // Before any thread exists, so that every thread inherits the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  aquavis::service::SetLogLevel(opt.log_level);
  LogStart();

  aquavis::service::Metrics metrics;
  std::string error;
  int metrics_port = 0;
  std::unique_ptr<prometheus::Exposer> exposer = StartExposer(opt, &metrics, &metrics_port, &error);
  if (!error.empty()) return Fail(error);
  aquavis::service::WorkerPool pool(PoolOptionsOf(opt), &metrics);
  std::optional<aquavis::service::AuthzPolicy> policy;
  if (!opt.authz_policy.empty()) {
    std::string text;
    if (!ReadFile(opt.authz_policy, &text))
      return Fail("--authz-policy: cannot read " + opt.authz_policy);
    auto parsed = aquavis::service::AuthzPolicy::Parse(text, opt.authz_policy);
    if (!parsed.ok()) flags.Fail("--authz-policy: " + parsed.status().message());
    policy = std::move(parsed).value();
    Log(LogLevel::kInfo,
        "authorization: " + std::to_string(policy->rules()) + " rules from " + opt.authz_policy);
  }
  aquavis::service::PlannerServiceImpl service(&pool, &metrics, LimitsOf(opt),
                                               policy ? &*policy : nullptr);
  auto creds = Credentials(opt, &error);
  if (!creds) return Fail(error);
  int port = 0;
  std::unique_ptr<grpc::Server> server = BuildServer(opt, creds, &service, &port);
  if (!server || port == 0) return Fail("--listen " + opt.listen + ": cannot listen");
  grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService();
  // NOT_SERVING until the workers are warm, for the server as a whole ("") and for the service.
  health->SetServingStatus(aquavis::v1::PlannerService::service_full_name(), false);
  health->SetServingStatus(false);
  if (!opt.port_file.empty() && !WritePortFile(opt.port_file, port, metrics_port)) {
    return Fail("--port-file " + opt.port_file + ": cannot write");
  }
  Log(LogLevel::kInfo, "listening on port " + std::to_string(port) + " (metrics port " +
                           std::to_string(metrics_port) + "); starting " +
                           std::to_string(opt.workers) + " solver workers");
  if (const aquavis::Status started = pool.Start(); !started.ok()) {
    server->Shutdown();
    return Fail("cannot start the solver workers: " + started.message(), 1);
  }
  service.SetReady(true);
  health->SetServingStatus(true);
  Log(LogLevel::kInfo, "serving: " + std::to_string(opt.workers) + " workers, queue " +
                           std::to_string(opt.queue) + ", " +
                           (opt.tls_cert.empty()        ? "plaintext"
                            : opt.tls_client_ca.empty() ? "TLS"
                                                        : "mTLS"));
  std::thread signals([&] { DrainOnSignal(stop_signals, opt, server.get(), &service); });
  server->Wait();
  signals.join();
  pool.Stop();
  StopExposer(std::move(exposer), opt.metrics_address, metrics_port);
  Log(LogLevel::kInfo, "stopped");
  return 0;
}

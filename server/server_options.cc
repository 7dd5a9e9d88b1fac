#include "server_options.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <thread>

namespace aquavis::service {
namespace {

using program::FlagTable;

// The variable of a flag: AQUAVIS_ plus its name in upper case, '-' as '_'.
std::string EnvName(const std::string& flag) {
  std::string e = "AQUAVIS_";
  for (char c : flag.substr(2)) e += c == '-' ? '_' : static_cast<char>(std::toupper(c));
  return e;
}

program::Setter Address(std::string* out, bool may_be_off) {
  return [out, may_be_off](const std::string& v) {
    if (may_be_off && v == "off") return *out = v, std::string();
    if (v.find(':') == std::string::npos) {
      return std::string("expected host:port") + (may_be_off ? " or off" : "") + ", got '" + v +
             "'";
    }
    *out = v;
    return std::string();
  };
}

}  // namespace

namespace {

// Where the server listens and how many workers it runs.
void AddServingFlags(FlagTable& t, ServerOptions* o) {
  t.Custom("--listen", "HOST:PORT", "", "gRPC listen address (port 0: any free port)",
           Address(&o->listen, false))
      .Default(o->listen);
  t.Custom("--metrics-address", "HOST:PORT|off", "", "Prometheus /metrics listen address",
           Address(&o->metrics_address, true))
      .Default(o->metrics_address);
  t.String("--port-file", &o->port_file, "FILE",
           "once listening, write the lines 'grpc_port N' and 'metrics_port M' here");
  t.Int("--workers", &o->workers, 1, 256, "N", "solver worker processes").Default("the CPU count");
  t.Int("--queue", &o->queue, 0, 100000, "N",
        "calls that may wait for a worker; beyond, RESOURCE_EXHAUSTED")
      .Default("2 x workers");
}

// What one request may ask for, and the time it gets.
void AddLimitFlags(FlagTable& t, ServerOptions* o) {
  t.Int("--max-message-bytes", &o->max_message_bytes, 1024, 1L << 30, "BYTES",
        "largest request accepted");
  t.Int("--max-points", &o->max_points, 1, 100000000, "N", "points over all clouds of a request");
  t.Int("--max-triangles", &o->max_triangles, 0, 100000000, "N",
        "mesh triangles over all obstacles of a request");
  t.Int("--max-voxels", &o->max_voxels, 1, 1000000000, "N",
        "bound on a request's occupied voxels: min(cloud points, cells of its bounding box)");
  t.Int("--max-objectives", &o->max_objectives, 1, 1000000, "N",
        "objectives a call may score against (memory capacity or entries, plus listed ones)");
  t.Int("--max-trajectory-states", &o->max_trajectory_states, 2, 10000000, "N",
        "states of an EvaluateTrajectory trajectory");
  t.Int(
      "--worker-memory-limit", &o->worker_memory_limit, 0, 1L << 50, "BYTES",
      "data bytes (heap, private mappings) each solver worker may hold, by setrlimit(RLIMIT_DATA); "
      "a request that needs more fails alone with RESOURCE_EXHAUSTED (0: no limit; not "
      "enforced in AddressSanitizer builds)");
  t.Int("--map-cache-bytes", &o->map_cache_bytes, 0, 1L << 40, "BYTES",
        "bytes of maps sent with their digests that each solver worker keeps, so that later "
        "requests may name them by digest (0: none kept; a request by digest is then answered "
        "NOT_FOUND and the client sends the map)");
  t.Number("--default-budget", &o->default_budget, 0, 3600, true, "SECONDS",
           "planning time of a request that sets no time_budget (at most --max-budget)");
  t.Number("--max-budget", &o->max_budget, 0, 3600, true, "SECONDS",
           "cap on every request's planning time");
}

// Shutdown, hung workers and the connection limits (docs/hardening.md).
void AddConnectionFlags(FlagTable& t, ServerOptions* o) {
  t.Number("--grace", &o->grace, 0, 3600, true, "SECONDS",
           "time in-flight calls get to finish after SIGTERM or SIGINT");
  t.Number("--worker-hang-margin", &o->worker_hang_margin, 0, 3600, true, "SECONDS",
           "a worker still silent this long past its call's budget (or deadline) is killed and "
           "replaced, the call answered INTERNAL");
  t.Number("--keepalive-time", &o->keepalive_time, 0, 86400, true, "SECONDS",
           "the server pings a connection idle this long; no answer within --keepalive-timeout "
           "closes it and ends its calls");
  t.Number("--keepalive-timeout", &o->keepalive_timeout, 0, 3600, true, "SECONDS",
           "how long a keepalive ping may go unanswered");
  t.Number("--min-ping-interval", &o->min_ping_interval, 0, 86400, false, "SECONDS",
           "clients pinging more often than this without data get GOAWAY (too_many_pings) after "
           "2 strikes");
  t.Number("--max-connection-age", &o->max_connection_age, 0, 1e7, false, "SECONDS",
           "connections older than this are sent GOAWAY, so clients reconnect and balancers "
           "rebalance (0: never)");
  t.Number("--max-connection-age-grace", &o->max_connection_age_grace, 0, 86400, false, "SECONDS",
           "time the calls of an aged connection get to finish before it is closed");
  t.Int("--max-concurrent-streams", &o->max_concurrent_streams, 1, 100000, "N",
        "calls one connection may have open at once (more wait in the client)");
}

// Reflection, TLS, authorization and logging.
void AddSecurityFlags(FlagTable& t, ServerOptions* o) {
  t.Bool("--reflection", &o->reflection, "serve gRPC server reflection (grpc.reflection.v1alpha)");
  t.String("--tls-cert", &o->tls_cert, "FILE", "PEM certificate chain: serve TLS (with --tls-key)");
  t.String("--tls-key", &o->tls_key, "FILE", "PEM private key of --tls-cert");
  t.String("--tls-client-ca", &o->tls_client_ca, "FILE",
           "PEM CA bundle: require client certificates signed by it (mTLS)");
  t.String("--authz-policy", &o->authz_policy, "FILE",
           "with --tls-client-ca: which client certificate identities (cn:NAME, san:VALUE) may "
           "call which methods; others get PERMISSION_DENIED (docs/hardening.md)");
  t.Custom("--log-level", "LEVEL", "error, warn, info or debug",
           "log verbosity on stderr (info: one line per request)",
           [o](const std::string& v) {
             if (v != "error" && v != "warn" && v != "info" && v != "debug") {
               return "must be error, warn, info or debug, got '" + v + "'";
             }
             o->log_level = v;
             return std::string();
           })
      .Default(o->log_level);
}

}  // namespace

FlagTable ServerOptions::Flags(ServerOptions* o) {
  FlagTable t("aquavis-server",
              "Perception-aware trajectory planning over gRPC (aquavis.v1.PlannerService), with "
              "a pool of solver worker processes, Prometheus metrics, health and reflection.");
  AddServingFlags(t, o);
  AddLimitFlags(t, o);
  AddConnectionFlags(t, o);
  AddSecurityFlags(t, o);
  std::vector<program::Flag> flags = t.flags();
  for (const program::Flag& f : flags) {
    if (f.name != "--help" && f.name != "--version") t.SetEnv(f.name, EnvName(f.name));
  }
  t.Section("Signals",
            "SIGTERM or SIGINT: health goes NOT_SERVING, new calls are refused, in-flight calls\n"
            "get --grace seconds, the rest are cancelled, the workers stop, exit 0.");
  t.Section("Workers",
            "The server starts its solver workers itself, as this binary with --worker PID as\n"
            "its arguments (frames on stdin and stdout); that is not for users.");
  t.ExitCode(0, "stopped by SIGTERM or SIGINT after draining");
  t.ExitCode(1, "the solver workers could not be started");
  t.ExitCode(program::kUsageError,
             "a bad flag or variable, an unreadable TLS file, or an address that cannot listen");
  return t;
}

Status ServerOptions::Finish() {
  if (workers == 0) workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (queue < 0) queue = 2 * workers;
  if (default_budget > max_budget) {
    return Status::InvalidArgument("--default-budget", "must not exceed --max-budget");
  }
  if (tls_cert.empty() != tls_key.empty()) {
    return Status::InvalidArgument(tls_cert.empty() ? "--tls-cert" : "--tls-key",
                                   "--tls-cert and --tls-key go together");
  }
  if (!tls_client_ca.empty() && tls_cert.empty()) {
    return Status::InvalidArgument("--tls-client-ca", "needs --tls-cert and --tls-key");
  }
  if (!authz_policy.empty() && tls_client_ca.empty()) {
    return Status::InvalidArgument(
        "--authz-policy",
        "needs --tls-client-ca (identities come from verified client certificates)");
  }
  for (const std::string* f : {&tls_cert, &tls_key, &tls_client_ca, &authz_policy}) {
    if (!f->empty() && ::access(f->c_str(), R_OK) != 0) {
      const char* which = f == &tls_cert       ? "--tls-cert"
                          : f == &tls_key      ? "--tls-key"
                          : f == &authz_policy ? "--authz-policy"
                                               : "--tls-client-ca";
      return Status::InvalidArgument(which, "cannot read '" + *f + "'");
    }
  }
  return Status::Ok();
}

StatusOr<ServerOptions> ServerOptions::Parse(const std::vector<std::string>& args,
                                             const std::map<std::string, std::string>& env) {
  ServerOptions o;
  const FlagTable t = Flags(&o);
  const FlagTable::Result r = t.Parse(args, program::MapEnvironment(env));
  if (r.action == FlagTable::Action::kError) {
    return Status(StatusCode::kInvalidArgument, r.error);
  }
  if (r.action != FlagTable::Action::kRun) {
    return Status(StatusCode::kInvalidArgument, "--help, --version: not options to run with");
  }
  AQUAVIS_RETURN_IF_ERROR(o.Finish());
  return o;
}

}  // namespace aquavis::service

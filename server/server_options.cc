#include "server_options.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <thread>

namespace aquavis::service {
namespace {

struct Flag {
  const char* name;
  const char* help;
  std::function<Status(const std::string& value, ServerOptions* o)> set;
  bool boolean = false;
};

Status Bad(const std::string& flag, const std::string& reason) {
  return Status::InvalidArgument("--" + flag, reason);
}

Status ParseInt(const std::string& flag, const std::string& v, long lo, long hi, long* out) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0) return Bad(flag, "not an integer: '" + v + "'");
  if (x < lo || x > hi) {
    return Bad(flag, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                         std::to_string(x));
  }
  *out = x;
  return Status::Ok();
}

Status ParseSeconds(const std::string& flag, const std::string& v, double* out) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') return Bad(flag, "not a number: '" + v + "'");
  if (!(std::isfinite(x) && x > 0 && x <= 3600)) {
    return Bad(flag, "must be in (0, 3600] seconds, got " + v);
  }
  *out = x;
  return Status::Ok();
}

Status ParseBool(const std::string& flag, const std::string& v, bool* out) {
  if (v == "1" || v == "true" || v == "yes" || v == "on") {
    *out = true;
  } else if (v == "0" || v == "false" || v == "no" || v == "off") {
    *out = false;
  } else {
    return Bad(flag, "must be true or false, got '" + v + "'");
  }
  return Status::Ok();
}

const std::vector<Flag>& Flags() {
  static const std::vector<Flag> flags = {
      {"listen", "gRPC listen address host:port (port 0: any free port) [0.0.0.0:50051]",
       [](const std::string& v, ServerOptions* o) {
         if (v.find(':') == std::string::npos)
           return Bad("listen", "expected host:port, got '" + v + "'");
         o->listen = v;
         return Status::Ok();
       }},
      {"metrics-address", "Prometheus /metrics host:port, or off [0.0.0.0:9464]",
       [](const std::string& v, ServerOptions* o) {
         if (v != "off" && v.find(':') == std::string::npos) {
           return Bad("metrics-address", "expected host:port or off, got '" + v + "'");
         }
         o->metrics_address = v;
         return Status::Ok();
       }},
      {"port-file", "write 'grpc_port N' and 'metrics_port M' lines here once listening",
       [](const std::string& v, ServerOptions* o) {
         o->port_file = v;
         return Status::Ok();
       }},
      {"workers", "solver worker processes [CPU count]",
       [](const std::string& v, ServerOptions* o) {
         long x = 0;
         AQUAVIS_RETURN_IF_ERROR(ParseInt("workers", v, 1, 256, &x));
         o->workers = static_cast<int>(x);
         return Status::Ok();
       }},
      {"queue", "calls that may wait for a worker; beyond, RESOURCE_EXHAUSTED [2 x workers]",
       [](const std::string& v, ServerOptions* o) {
         long x = 0;
         AQUAVIS_RETURN_IF_ERROR(ParseInt("queue", v, 0, 100000, &x));
         o->queue = static_cast<int>(x);
         return Status::Ok();
       }},
      {"max-message-bytes", "largest request accepted, bytes [67108864 = 64 MiB]",
       [](const std::string& v, ServerOptions* o) {
         long x = 0;
         AQUAVIS_RETURN_IF_ERROR(ParseInt("max-message-bytes", v, 1024, 1L << 30, &x));
         o->max_message_bytes = static_cast<int>(x);
         return Status::Ok();
       }},
      {"max-points", "points over all clouds of one request [4000000]",
       [](const std::string& v, ServerOptions* o) {
         return ParseInt("max-points", v, 1, 100000000, &o->max_points);
       }},
      {"default-budget", "planning seconds for requests that set no time_budget [2]",
       [](const std::string& v, ServerOptions* o) {
         return ParseSeconds("default-budget", v, &o->default_budget);
       }},
      {"max-budget", "cap on every request's planning seconds [30]",
       [](const std::string& v, ServerOptions* o) {
         return ParseSeconds("max-budget", v, &o->max_budget);
       }},
      {"grace", "seconds in-flight calls may finish after SIGTERM/SIGINT [10]",
       [](const std::string& v, ServerOptions* o) { return ParseSeconds("grace", v, &o->grace); }},
      {"reflection", "serve gRPC server reflection (grpc.reflection.v1alpha) [true]",
       [](const std::string& v, ServerOptions* o) {
         return ParseBool("reflection", v, &o->reflection);
       },
       true},
      {"tls-cert", "PEM certificate chain: serve TLS",
       [](const std::string& v, ServerOptions* o) {
         o->tls_cert = v;
         return Status::Ok();
       }},
      {"tls-key", "PEM private key of --tls-cert",
       [](const std::string& v, ServerOptions* o) {
         o->tls_key = v;
         return Status::Ok();
       }},
      {"tls-client-ca", "PEM CA bundle: require client certificates signed by it (mTLS)",
       [](const std::string& v, ServerOptions* o) {
         o->tls_client_ca = v;
         return Status::Ok();
       }},
      {"log-level", "error, warn, info (one line per request) or debug [info]",
       [](const std::string& v, ServerOptions* o) {
         if (v != "error" && v != "warn" && v != "info" && v != "debug") {
           return Bad("log-level", "must be error, warn, info or debug, got '" + v + "'");
         }
         o->log_level = v;
         return Status::Ok();
       }},
  };
  return flags;
}

std::string EnvName(const std::string& flag) {
  std::string e = "AQUAVIS_";
  for (char c : flag) e += c == '-' ? '_' : static_cast<char>(std::toupper(c));
  return e;
}

}  // namespace

StatusOr<ServerOptions> ServerOptions::Parse(const std::vector<std::string>& args,
                                             const std::map<std::string, std::string>& env) {
  ServerOptions o;
  for (const Flag& f : Flags()) {
    auto it = env.find(EnvName(f.name));
    if (it == env.end()) continue;
    if (Status s = f.set(it->second, &o); !s.ok()) {
      return Status::InvalidArgument(EnvName(f.name), s.message());
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) return Status::InvalidArgument(a, "unexpected argument");
    std::string name = a.substr(2), value;
    bool has_value = false;
    if (const std::size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const Flag* flag = nullptr;
    bool negated = false;
    for (const Flag& f : Flags()) {
      if (name == f.name) flag = &f;
      if (f.boolean && name == std::string("no-") + f.name) flag = &f, negated = true;
    }
    if (flag == nullptr) return Status::InvalidArgument("--" + name, "unknown flag (see --help)");
    if (!has_value) {
      if (flag->boolean) {
        value = negated ? "false" : "true";
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        return Status::InvalidArgument("--" + name, "needs a value");
      }
    }
    AQUAVIS_RETURN_IF_ERROR(flag->set(value, &o));
  }
  if (o.workers == 0) {
    o.workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }
  if (o.queue < 0) o.queue = 2 * o.workers;
  if (o.default_budget > o.max_budget) {
    return Status::InvalidArgument("--default-budget", "must not exceed --max-budget");
  }
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    return Status::InvalidArgument(o.tls_cert.empty() ? "--tls-cert" : "--tls-key",
                                   "--tls-cert and --tls-key go together");
  }
  if (!o.tls_client_ca.empty() && o.tls_cert.empty()) {
    return Status::InvalidArgument("--tls-client-ca", "needs --tls-cert and --tls-key");
  }
  for (const std::string* f : {&o.tls_cert, &o.tls_key, &o.tls_client_ca}) {
    if (!f->empty() && ::access(f->c_str(), R_OK) != 0) {
      const char* which = f == &o.tls_cert  ? "--tls-cert"
                          : f == &o.tls_key ? "--tls-key"
                                            : "--tls-client-ca";
      return Status::InvalidArgument(which, "cannot read '" + *f + "'");
    }
  }
  return o;
}

std::string ServerOptions::Usage() {
  std::string u =
      "usage: aquavis-server [flags]\n"
      "Perception-aware trajectory planning over gRPC (aquavis.v1.PlannerService).\n"
      "Every flag may also be set by its environment variable (in brackets); flags win.\n\n";
  for (const Flag& f : Flags()) {
    u += "  --" + std::string(f.name) + (f.boolean ? "" : " VALUE") + "  (" + EnvName(f.name) +
         ")\n      " + f.help + "\n";
  }
  return u;
}

}  // namespace aquavis::service

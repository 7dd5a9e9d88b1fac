// Test helper: runs the real aquavis-server binary on loopback (port 0, read back from
// --port-file), talks to it and stops it. Also a minimal HTTP GET for /metrics and a parser of
// the Prometheus text format.
#pragma once

#include <grpcpp/grpcpp.h>
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/v1/planner_service.grpc.pb.h"

namespace aquavis::testing {

class ServerProcess {
 public:
  /// Starts `aquavis-server --listen 127.0.0.1:0 --metrics-address 127.0.0.1:0 --port-file ...`
  /// plus `extra` flags and waits until it is SERVING (or fails the test).
  explicit ServerProcess(std::vector<std::string> extra = {}, bool wait_serving = true);
  ~ServerProcess();

  int port() const { return port_; }
  int metrics_port() const { return metrics_port_; }
  pid_t pid() const { return pid_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  std::shared_ptr<grpc::Channel> Channel() const;
  std::unique_ptr<aquavis::v1::PlannerService::Stub> Stub() const;

  /// Sends `sig` and waits up to `timeout` for the exit; returns the exit status (-1: timeout).
  int Signal(int sig, std::chrono::duration<double> timeout);
  /// The solver worker processes (children of the server).
  std::vector<pid_t> Workers() const;
  /// Everything the server wrote to stderr so far.
  std::string Log() const;
  bool running() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  int metrics_port_ = 0;
  std::string dir_;
};

/// GET http://127.0.0.1:port/metrics; empty on failure.
std::string HttpGet(int port, const std::string& path);
/// Prometheus text format: "name{labels}" -> value (labels as written, e.g. name{code="OK"}).
std::map<std::string, double> ParseMetrics(const std::string& text);
/// The value of a sample, 0 when absent.
double Metric(const std::map<std::string, double>& m, const std::string& key);
/// The value of a sample of `server`'s /metrics now, 0 when absent.
double MetricNow(const ServerProcess& server, const std::string& key);
/// Polls `pred` every 20 ms until it holds or `seconds` pass; its last value.
bool WaitFor(const std::function<bool()>& pred, double seconds);

/// A Plan request for a built-in scene (features = the scene's feature cloud).
aquavis::v1::PlanRequest PlanRequestFor(const BuiltinScene& scene, bool aquanav = false);
/// A plan that runs until its 60 s budget unless stopped: Pillars over a fine voxel floor, from the
/// straight line only, no iteration limit to speak of (server_process.cc says why it cycles).
aquavis::v1::PlanRequest SlowPlanRequest();

}  // namespace aquavis::testing

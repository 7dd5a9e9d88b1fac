// Load-aware balancing across servers: the power of two choices (Mitzenmacher, "The Power of Two
// Choices in Randomized Load Balancing", 2001). Each call draws two distinct servers uniformly at
// random and goes to the one with the lower load as this client sees it:
//     load(s) = calls in flight to s + (refusal_penalty if s refused a call less than
//               refusal_memory seconds ago, else 0),
// a refusal being RESOURCE_EXHAUSTED (the server's workers and queue were full). Ties go to the
// first draw. The default penalty is large: a server that refused within refusal_memory is taken
// only when the other draw refused too. A small one would make a full server that refuses at once
// look idle (a refusal is over in microseconds) and draw every call into it: measured with
// aquavis-load against servers that admit 1 and 7 calls, a penalty of 2 had 394 of 400 calls
// refused (docs/benchmarks.md). The other server of the pair is the call's fallback (Client: one
// more attempt there when the first is refused or unreachable). gRPC 1.51 has no least-request
// policy; its round_robin ignores load, so two servers that admit 3 calls each refuse calls with 4
// in flight whenever round robin puts 3 on one of them.
//
// Load hints (ClientOptions::load_hints): a server's answers carry its load ("aquavis-load:
// ADMITTED/CAPACITY/WORKERS", v1/metadata.h), which counts other clients' calls too. When both
// draws have a hint younger than hint_memory, the call goes where it would wait least:
//     wait(s) = (busy(s) + 1) / WORKERS of s,   busy(s) = max(in flight to s, ADMITTED of s),
//               + refusal_penalty when busy(s) >= CAPACITY of s (it would refuse) or s refused
//               within refusal_memory,
// so an idle server that admits one call is preferred to one that queues three behind its only
// worker, and a full one is left alone; without hints (an older server, none yet, or
// hint_memory 0) the calls in flight decide.
//
// A server the client cannot reach (its channel in TRANSIENT_FAILURE, SetReachable) counts the
// refusal penalty too, as gRPC's round_robin skips such subchannels: while another server is
// reachable no call waits out a dead one's connection attempts and retries first.
//
// Thread-safe and lock-free: atomic counters per server, a shared splitmix64 stream.
#pragma once

#include <grpcpp/support/status.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace aquavis::client {

struct LoadBalancerOptions {
  double refusal_memory = 0.1;  ///< seconds a refusal counts against its server, >= 0
  int refusal_penalty = 1000;   ///< calls in flight a recent refusal counts as, >= 0
  double hint_memory = 0.2;     ///< seconds a server's load hint is used; 0: hints ignored
                                ///< (the Client sets 0 unless ClientOptions::load_hints)
  std::uint64_t seed = 1;       ///< the draws' random stream
};

class LoadBalancer {
 public:
  /// `servers` >= 1.
  explicit LoadBalancer(std::size_t servers, LoadBalancerOptions options = {});

  struct Choice {
    std::size_t server = 0;    ///< where the call goes; its in-flight count is already raised
    std::size_t fallback = 0;  ///< the other draw (== server with one server)
  };
  /// The next call's server (counted in flight until Done).
  Choice Pick();
  /// Counts a call to `server` in flight (a fallback attempt).
  void Begin(std::size_t server);
  /// The call to `server` ended with `code`: no longer in flight; a RESOURCE_EXHAUSTED is
  /// remembered against the server for refusal_memory seconds.
  void Done(std::size_t server, grpc::StatusCode code);

  /// A call that ended with `code` goes once more to its fallback: the server was full
  /// (RESOURCE_EXHAUSTED) or unreachable (UNAVAILABLE).
  static bool FallsBack(grpc::StatusCode code) {
    return code == grpc::StatusCode::RESOURCE_EXHAUSTED || code == grpc::StatusCode::UNAVAILABLE;
  }

  /// A server's report of its load (a load trailer's three numbers).
  struct Hint {
    int admitted = 0, capacity = 1, workers = 1;
  };
  /// The server's answer said so (1 <= workers <= capacity <= 1e6, 0 <= admitted <= 1e6; other
  /// reports are ignored).
  void Report(std::size_t server, const Hint& hint);
  /// Reads a load trailer's value, "ADMITTED/CAPACITY/WORKERS" (decimal digits, each <= 1e6,
  /// 1 <= WORKERS <= CAPACITY): nullopt on anything else.
  static std::optional<Hint> ParseHint(const std::string& value);

  /// Whether the client can reach `server` now (its channel's state; reachable until told).
  void SetReachable(std::size_t server, bool reachable);

  int in_flight(std::size_t server) const;
  /// load(s) as above, now (the penalty also while unreachable).
  int Load(std::size_t server) const;
  /// wait(s) as above when the server's hint is fresh, else nullopt.
  std::optional<double> Wait(std::size_t server) const;
  std::size_t size() const { return n_; }

 private:
  struct Slot {
    std::atomic<int> in_flight{0};
    std::atomic<std::int64_t> refused_at{0};  ///< steady-clock nanoseconds; 0: never
    /// The last hint, ADMITTED << 40 | CAPACITY << 20 | WORKERS in one word (read together),
    /// and its time.
    std::atomic<std::uint64_t> hint{0};
    std::atomic<std::int64_t> hint_at{0};  ///< steady-clock nanoseconds; 0: none
    std::atomic<bool> unreachable{false};
  };
  /// The penalty a server carries now: a recent refusal, or unreachable.
  bool Penalized(const Slot& s) const;
  std::uint64_t Next();
  bool Recent(std::int64_t at, double memory) const;
  /// The call goes to b rather than a.
  bool Prefers(std::size_t b, std::size_t a) const;

  std::size_t n_;
  LoadBalancerOptions options_;
  std::unique_ptr<Slot[]> slots_;
  std::atomic<std::uint64_t> state_;
};

}  // namespace aquavis::client

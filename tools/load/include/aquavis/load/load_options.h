// How aquavis-load drives a server: closed or open loop, how long, with what deadline.
//
// Closed loop (`concurrency` > 0, no rate): that many calls always in flight; each answer starts
// the next call. Latency: from the call's send to its answer.
// Open loop (`rate` > 0, or `load` > 0 after a calibration): calls start at intended times drawn
// from a Poisson process (exponential gaps, mean 1/rate) or evenly spaced, whatever the server
// does; latency is measured from the intended time, so a server that falls behind shows its
// queueing in the figures instead of slowing the arrivals (coordinated omission).
// The measured phase follows `warmup` seconds of the same load, whose calls are reported apart,
// and ends when `requests` measured calls have been started or `duration` seconds have passed
// (whichever first); then every call still in flight is awaited: each ends with its answer, its
// deadline, or (after the deadline plus kDrainGrace) a client-side cancel. Nothing is dropped.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquavis/status/status.h"

namespace aquavis::load {

enum class Arrivals { kPoisson, kUniform };
const char* ToString(Arrivals a);  ///< "poisson", "uniform"

inline constexpr double kDefaultDeadline = 30.0;          ///< seconds per call
inline constexpr double kDefaultCalibration = 10.0;       ///< seconds, for `load`
inline constexpr int kDefaultCalibrationConcurrency = 4;  ///< calls in flight while calibrating
inline constexpr double kDrainGrace = 5.0;  ///< seconds after the deadline before a cancel
inline constexpr double kMaxRate = 100000;  ///< calls per second

struct LoadOptions {
  int concurrency = 0;  ///< closed loop: calls in flight, in [1, 10000]; with `load`: calibration
  double rate = 0;      ///< open loop: calls per second, in (0, kMaxRate]
  /// Open loop at this multiple of the capacity measured first (a closed loop of `concurrency`,
  /// default kDefaultCalibrationConcurrency, for `calibration` seconds; capacity = OK answers per
  /// second), in (0, 100].
  double load = 0;
  double calibration = kDefaultCalibration;  ///< seconds, in (0, 3600]
  Arrivals arrivals = Arrivals::kPoisson;
  long requests = 0;                   ///< measured calls; 0: bounded by `duration` only
  double duration = 0;                 ///< seconds of measured phase; 0: bounded by `requests` only
  double warmup = 0;                   ///< seconds before the measured phase, in [0, 3600]
  double deadline = kDefaultDeadline;  ///< seconds per call, in (0, 3600]
  std::uint64_t seed = 1;              ///< of the arrival times
  /// Processes to sample (resident memory, CPU time) with their children (a server and its
  /// workers on this host), once per `sample_interval` seconds and at the phase boundaries.
  std::vector<int> sample_pids;
  double sample_interval = 1.0;  ///< seconds, in [0.05, 3600]

  bool open_loop() const { return rate > 0 || load > 0; }
  /// The one check of every range above (fields named as the flags: "--rate: ...").
  Status Validate() const;
};

}  // namespace aquavis::load

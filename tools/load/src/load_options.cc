#include "aquavis/load/load_options.h"

#include <cmath>
#include <sstream>

namespace aquavis::load {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool In(double v, double lo, double hi, bool lo_open) {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
}

}  // namespace

const char* ToString(Arrivals a) { return a == Arrivals::kPoisson ? "poisson" : "uniform"; }

Status LoadOptions::Validate() const {
  if (rate != 0 && load != 0)
    return Status::InvalidArgument("--rate", "give --rate or --load, not both");
  if (rate != 0 && !In(rate, 0, kMaxRate, true)) {
    return Status::InvalidArgument("--rate",
                                   "must be in (0, " + Num(kMaxRate) + "], got " + Num(rate));
  }
  if (load != 0 && !In(load, 0, 100, true)) {
    return Status::InvalidArgument("--load", "must be in (0, 100], got " + Num(load));
  }
  if (rate > 0 && concurrency != 0) {
    return Status::InvalidArgument("--concurrency", "a closed loop; not with --rate (open loop)");
  }
  if (concurrency < 0 || concurrency > 10000) {
    return Status::InvalidArgument("--concurrency",
                                   "must be in [1, 10000], got " + Num(concurrency));
  }
  if (!open_loop() && concurrency == 0) {
    return Status::InvalidArgument("--concurrency", "needed (or --rate, or --load)");
  }
  if (!In(calibration, 0, 3600, true)) {
    return Status::InvalidArgument("--calibration",
                                   "must be in (0, 3600] seconds, got " + Num(calibration));
  }
  if (requests < 0)
    return Status::InvalidArgument("--requests", "must be >= 0, got " + Num(double(requests)));
  if (!(duration >= 0) || !std::isfinite(duration)) {
    return Status::InvalidArgument("--duration", "must be >= 0 seconds, got " + Num(duration));
  }
  if (requests == 0 && duration == 0) {
    return Status::InvalidArgument("--requests", "give --requests or --duration (or both)");
  }
  if (!In(warmup, 0, 3600, false)) {
    return Status::InvalidArgument("--warmup", "must be in [0, 3600] seconds, got " + Num(warmup));
  }
  if (!In(deadline, 0, 3600, true)) {
    return Status::InvalidArgument("--deadline",
                                   "must be in (0, 3600] seconds, got " + Num(deadline));
  }
  for (int pid : sample_pids) {
    if (pid <= 0) return Status::InvalidArgument("--sample-pid", "must be > 0, got " + Num(pid));
  }
  if (!In(sample_interval, 0.05, 3600, false)) {
    return Status::InvalidArgument("--sample-interval",
                                   "must be in [0.05, 3600] seconds, got " + Num(sample_interval));
  }
  return Status::Ok();
}

}  // namespace aquavis::load

// Resident memory and CPU time of processes on this host, read from Linux's /proc: a server and
// its solver workers (its children), so that a load run can report memory growth and CPU per call.
#pragma once

#include <vector>

#include "aquavis/load/load_runner.h"

namespace aquavis::load {

/// One sample of each of `pids` (role "server") and of each of their children (role "worker"),
/// stamped with `time` and `completed`. A process that is gone is skipped.
std::vector<ProcessSample> SampleProcesses(const std::vector<int>& pids, double time,
                                           long completed);

}  // namespace aquavis::load

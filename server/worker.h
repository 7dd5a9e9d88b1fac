// The solver worker process: aquavis-server started with --worker. It reads jobs (WorkerRequest)
// from stdin and writes one WorkerReply per job to stdout, one job at a time, so that Ipopt/MUMPS
// (not thread-safe) never runs twice in one process. A cancel message for the running job stops
// its solve within one Ipopt iteration. A warm-up plan runs before the "ready" handshake.
// The worker exits when stdin closes or the front end dies (PR_SET_PDEATHSIG); SIGINT and SIGTERM
// are ignored, since graceful shutdown is the front end's job.
#pragma once

#include <atomic>

#include "convert.h"
#include "worker.pb.h"

namespace aquavis::service {

/// Runs one job in this process. `cancel` (may be null) stops a running plan.
internal::WorkerReply HandleJob(const internal::WorkerRequest& job,
                                const std::atomic<bool>* cancel);

/// The worker process main loop; returns the process exit code. `front_end_pid`: the process that
/// spawned this worker (`aquavis-server --worker PID`); if we are no longer its child, it died
/// before we started, and we exit 1. 0: no such check.
int RunWorker(int in_fd, int out_fd, long front_end_pid = 0);

}  // namespace aquavis::service

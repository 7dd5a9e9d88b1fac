// The solver worker process: aquavis-server started with --worker. It reads jobs (WorkerRequest)
// from stdin and writes one WorkerReply per job to stdout, one job at a time, so that Ipopt/MUMPS
// (not thread-safe) never runs twice in one process. A cancel message for the running job stops
// its solve within one Ipopt iteration. A warm-up plan runs before the "ready" handshake.
// The worker exits when stdin closes or the front end dies (PR_SET_PDEATHSIG); SIGINT and SIGTERM
// are ignored, since graceful shutdown is the front end's job.
#pragma once

#include <atomic>
#include <cstddef>

#include "aquavis/convert/convert.h"
#include "map_cache.h"
#include "worker.pb.h"

namespace aquavis::service {

/// Runs one job in this process. `cancel` (may be null) stops a running plan. `cache` (may be
/// null: none) holds the clouds sent with digests; the reply says what it gained and lost.
worker::WorkerReply HandleJob(const worker::WorkerRequest& job, const std::atomic<bool>* cancel,
                              MapCache* cache = nullptr);

/// The worker process main loop; returns the process exit code. `front_end_pid`: the process that
/// spawned this worker (`aquavis-server --worker PID`); if we are no longer its child, it died
/// before we started, and we exit 1. 0: no such check. `memory_limit` > 0: bytes of data (heap and
/// private writable mappings) this process may hold, set with setrlimit(RLIMIT_DATA) before the
/// warm-up; an allocation past it fails, and the job is answered RESOURCE_EXHAUSTED (or, if the
/// failure is in code that cannot report it, the worker dies and only its job fails). Not applied
/// under AddressSanitizer, whose shadow memory counts as data. `cache_bytes`: the map cache's
/// bound (map_cache.h; --map-cache-bytes).
int RunWorker(int in_fd, int out_fd, long front_end_pid = 0, long memory_limit = 0,
              std::size_t cache_bytes = 0);

}  // namespace aquavis::service

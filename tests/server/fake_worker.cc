// A stand-in solver worker for the pool's unit tests (worker_pool_test.cc): it speaks the pipe
// protocol (framing.h, worker.proto) and does what its request bytes say instead of planning.
//   fake_worker ready            the handshake, then per job: accepted, then a reply
//   fake_worker never-ready      exits before the handshake
// Request bytes: "echo:X" (reply OK, response X), "sleep:MS" (then OK), "die" (exit after
// accepting), "die-first:FILE" (exit before accepting unless FILE exists; creates it), "hang"
// (accept, then never answer). Cancel messages are read and ignored.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "framing.h"
#include "worker.pb.h"

using aquavis::service::ReadFrame;
using aquavis::service::WriteFrame;
namespace worker = aquavis::worker;

namespace {

bool StartsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

worker::WorkerReply Answer(const worker::WorkerRequest& job) {
  worker::WorkerReply r;
  r.set_id(job.id());
  r.set_code(0);
  r.set_outcome("FAKE");
  const std::string& what = job.request();
  if (StartsWith(what, "echo:")) r.set_response(what.substr(5));
  if (StartsWith(what, "sleep:")) {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(what.c_str() + 6)));
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "ready";
  if (mode == "never-ready") return 3;
  worker::WorkerReply ready;
  ready.set_ready(true);
  if (!WriteFrame(1, ready)) return 1;
  worker::WorkerRequest job;
  while (ReadFrame(0, &job)) {
    if (job.cancel()) continue;
    const std::string& what = job.request();
    if (StartsWith(what, "die-first:")) {
      const std::string file = what.substr(10);
      if (!std::ifstream(file)) {
        std::ofstream(file) << "died once\n";
        return 4;
      }
    }
    worker::WorkerReply accepted;
    accepted.set_id(job.id());
    accepted.set_accepted(true);
    if (!WriteFrame(1, accepted)) return 1;
    if (what == "die") return 5;
    if (what == "hang") {
      while (true) ::pause();
    }
    if (!WriteFrame(1, Answer(job))) return 1;
  }
  return 0;
}

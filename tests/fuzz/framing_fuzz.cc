// Fuzz target: the worker pipe framing (server/framing.h) on arbitrary bytes. Properties: reading
// never crashes or over-allocates (a length over kMaxFrameBytes is refused before allocating), and
// every frame that reads back is written again as the same bytes and reads back equal.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "framing.h"
#include "fuzz_check.h"
#include "worker.pb.h"

namespace {

// An in-memory file holding `bytes`, positioned at its start (pipes would block past 64 KiB).
int MemFile(const std::uint8_t* data, std::size_t size) {
  const int fd = ::memfd_create("frame", MFD_CLOEXEC);
  AQUAVIS_FUZZ_CHECK(fd >= 0, "memfd_create failed");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd, data + done, size - done);
    AQUAVIS_FUZZ_CHECK(w > 0, "write to memfd failed");
    done += static_cast<std::size_t>(w);
  }
  ::lseek(fd, 0, SEEK_SET);
  return fd;
}

template <typename Message>
void ReadAll(const std::uint8_t* data, std::size_t size) {
  const int fd = MemFile(data, size);
  for (int frames = 0; frames < 64; ++frames) {
    Message m;
    if (!aquavis::service::ReadFrame(fd, &m)) break;
    const std::string bytes = m.SerializeAsString();
    const int out = ::memfd_create("again", MFD_CLOEXEC);
    AQUAVIS_FUZZ_CHECK(aquavis::service::WriteFrame(out, m), "a frame that read cannot be written");
    ::lseek(out, 0, SEEK_SET);
    Message again;
    AQUAVIS_FUZZ_CHECK(aquavis::service::ReadFrame(out, &again), "a written frame does not read");
    AQUAVIS_FUZZ_CHECK(again.SerializeAsString() == bytes, "a frame changed on its round trip");
    ::close(out);
  }
  ::close(fd);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Both directions of the protocol parse the same framing.
  ReadAll<aquavis::worker::WorkerRequest>(data, size);
  ReadAll<aquavis::worker::WorkerReply>(data, size);
  return 0;
}

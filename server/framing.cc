#include "framing.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <string>

namespace aquavis::service {
namespace {

// Waits until `fd` is ready for `events`; false when `deadline` passes first.
bool Wait(int fd, short events, FrameDeadline deadline, bool* timed_out) {
  while (true) {
    int ms = -1;
    if (deadline != kNoFrameDeadline) {
      const auto left =
          std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      ms = static_cast<int>(std::max<std::chrono::milliseconds::rep>(0, left.count()));
    }
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0 && timed_out != nullptr) *timed_out = true;
    return r > 0;
  }
}

bool WriteAll(int fd, const char* data, std::size_t n, FrameDeadline deadline, bool* timed_out) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!Wait(fd, POLLOUT, deadline, timed_out)) return false;
      continue;
    }
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool ReadAll(int fd, char* data, std::size_t n, FrameDeadline deadline, bool* timed_out) {
  while (n > 0) {
    const ssize_t r = ::read(fd, data, n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!Wait(fd, POLLIN, deadline, timed_out)) return false;
      continue;
    }
    if (r <= 0) return false;
    data += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace

bool WriteFrame(int fd, const google::protobuf::MessageLite& message, FrameDeadline deadline,
                bool* timed_out) {
  std::string bytes;
  if (!message.SerializeToString(&bytes) || bytes.size() > kMaxFrameBytes) return false;
  const auto n = static_cast<std::uint32_t>(bytes.size());
  const char header[4] = {static_cast<char>(n & 0xff), static_cast<char>((n >> 8) & 0xff),
                          static_cast<char>((n >> 16) & 0xff), static_cast<char>((n >> 24) & 0xff)};
  return WriteAll(fd, header, 4, deadline, timed_out) &&
         WriteAll(fd, bytes.data(), bytes.size(), deadline, timed_out);
}

bool ReadFrame(int fd, google::protobuf::MessageLite* message, FrameDeadline deadline,
               bool* timed_out) {
  unsigned char header[4];
  if (!ReadAll(fd, reinterpret_cast<char*>(header), 4, deadline, timed_out)) return false;
  const std::uint32_t n = header[0] | (header[1] << 8) | (header[2] << 16) |
                          (static_cast<std::uint32_t>(header[3]) << 24);
  if (n > kMaxFrameBytes) return false;
  // Grown as the bytes arrive, so that a length a peer claims but never sends costs nothing.
  constexpr std::size_t kChunk = 1u << 20;
  std::string bytes;
  while (bytes.size() < n) {
    const std::size_t have = bytes.size();
    bytes.resize(have + std::min<std::size_t>(kChunk, n - have));
    if (!ReadAll(fd, bytes.data() + have, bytes.size() - have, deadline, timed_out)) return false;
  }
  return message->ParseFromString(bytes);
}

}  // namespace aquavis::service

// Length-prefixed protobuf messages over pipes (the worker protocol): a 4-byte little-endian
// length, then the serialized message. Writes and reads retry on EINTR and short transfers; on a
// non-blocking descriptor they wait for it (poll) until `deadline`. A frame's buffer grows with
// the bytes received, never to the length its header claims.
#pragma once

#include <google/protobuf/message_lite.h>

#include <chrono>
#include <cstdint>

namespace aquavis::service {

/// Largest frame accepted (a 64 MiB request plus headroom); a longer length is a protocol error.
constexpr std::uint32_t kMaxFrameBytes = 512u << 20;

using FrameDeadline = std::chrono::steady_clock::time_point;
constexpr FrameDeadline kNoFrameDeadline = FrameDeadline::max();

/// False when the pipe is closed or broken (the peer is gone), or `deadline` passed (then
/// *timed_out is set, when given).
bool WriteFrame(int fd, const google::protobuf::MessageLite& message,
                FrameDeadline deadline = kNoFrameDeadline, bool* timed_out = nullptr);
/// False on end of file, a broken pipe, an oversized frame, bytes that do not parse, or
/// `deadline` passing (then *timed_out is set, when given).
bool ReadFrame(int fd, google::protobuf::MessageLite* message,
               FrameDeadline deadline = kNoFrameDeadline, bool* timed_out = nullptr);

}  // namespace aquavis::service

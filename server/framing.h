// Length-prefixed protobuf messages over pipes (the worker protocol): a 4-byte little-endian
// length, then the serialized message. Writes and reads retry on EINTR and short transfers.
#pragma once

#include <google/protobuf/message_lite.h>

#include <cstdint>

namespace aquavis::service {

/// Largest frame accepted (a 64 MiB request plus headroom); a longer length is a protocol error.
constexpr std::uint32_t kMaxFrameBytes = 512u << 20;

/// False when the pipe is closed or broken (the peer is gone).
bool WriteFrame(int fd, const google::protobuf::MessageLite& message);
/// False on end of file, a broken pipe, an oversized frame or bytes that do not parse.
bool ReadFrame(int fd, google::protobuf::MessageLite* message);

}  // namespace aquavis::service

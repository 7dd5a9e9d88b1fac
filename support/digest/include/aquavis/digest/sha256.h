// SHA-256 (FIPS 180-4), the content digest that names a map the server may already hold
// (PlanRequest scene.obstacle_cloud_digest, proto/aquavis/v1/types.proto).
//
// Two implementations of one function, chosen at run time: the x86 SHA extensions
// (sha256rnds2, sha256msg1/2) when the CPU has them, and portable C++ (the spec's rounds) on any
// other. Both are tested against the spec's examples and against each other on random lengths
// (tests/support/sha256_test.cc). Throughput is in docs/benchmarks.md ("A map sent once").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace aquavis::digest {

using Sha256Digest = std::array<std::uint8_t, 32>;

/// Incremental SHA-256: Update() any number of times, then Final() once.
class Sha256 {
 public:
  enum class Implementation { kAuto, kPortable, kShaExtensions };

  /// kShaExtensions on a CPU without them falls back to kPortable (see implementation()).
  explicit Sha256(Implementation impl = Implementation::kAuto);
  void Update(const void* data, std::size_t size);
  void Update(std::string_view bytes) { Update(bytes.data(), bytes.size()); }
  Sha256Digest Final();
  /// The implementation in use: kPortable or kShaExtensions.
  Implementation implementation() const { return impl_; }
  /// True when this CPU has the x86 SHA extensions (and SSE4.1).
  static bool HasShaExtensions();

 private:
  void Blocks(const std::uint8_t* data, std::size_t blocks);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes
  Implementation impl_;
};

/// The digest of `bytes` in one call.
Sha256Digest Sha256Of(std::string_view bytes);
/// The digest as 32 raw bytes in a string (the proto's `bytes` field).
std::string Sha256Bytes(std::string_view bytes);
/// 64 lower-case hex digits of raw digest bytes (any length: two digits a byte).
std::string Hex(std::string_view raw);

}  // namespace aquavis::digest

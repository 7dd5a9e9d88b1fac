// SplitMix64: a tiny generator whose output is the same on every platform and standard library
// (std:: distributions are not), so scenes and sampling are reproducible bit for bit. Used by the
// planner's sampling (RRT-Connect) and by the built-in scenes (aquavis::scenes).
#pragma once

#include <cstdint>

namespace aquavis {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return lo + (hi - lo) * double(z >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t s_;
};

}  // namespace aquavis

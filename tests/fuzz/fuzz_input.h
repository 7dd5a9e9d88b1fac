// A reader of fuzzer bytes as bounded values, for the structured fuzz targets. Deterministic: the
// same bytes give the same values; past the end every read gives its lowest value, so a short
// input is a small problem, never an error.
//
// Value(lo, hi) is mostly a number in [lo, hi] (16 bits of resolution) and, one read in sixteen, a
// hostile one (NaN, +-infinity, 0, a negative, a huge or a denormal number), so that validation is
// exercised on every field and not only on the first.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace aquavis::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - pos_; }

  std::uint8_t Byte() { return empty() ? 0 : data_[pos_++]; }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Byte() | (Byte() << 8)); }
  bool Bool() { return (Byte() & 1) != 0; }

  /// An integer in [lo, hi] (hi >= lo).
  int IntIn(int lo, int hi) {
    const auto span = static_cast<std::uint32_t>(hi - lo) + 1;
    const std::uint32_t raw = span <= 256 ? Byte() : U16();
    return lo + static_cast<int>(raw % span);
  }

  /// A number in [lo, hi], or one read in sixteen a hostile value.
  double Value(double lo, double hi) {
    const std::uint8_t tag = Byte();
    if ((tag & 0x0f) == 0x0f) return Hostile(tag >> 4);
    return InRange(lo, hi);
  }

  /// A number in [lo, hi], never hostile.
  double InRange(double lo, double hi) { return lo + (hi - lo) * (U16() / 65535.0); }

 private:
  static double Hostile(int which) {
    switch (which % 8) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -std::numeric_limits<double>::infinity();
      case 3:
        return 0.0;
      case 4:
        return -1.0;
      case 5:
        return 1e300;
      case 6:
        return std::numeric_limits<double>::denorm_min();
      default:
        return 1e-12;
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace aquavis::fuzz

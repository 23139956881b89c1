#pragma once
/// \file fuzz_input.h
/// Reads a fuzzer's bytes as typed values: small integers, doubles either decoded from a
/// "structured" byte (a grid position plus a perturbation: deep into the solver) or taken raw
/// (any IEEE value, NaN and infinities included: into validation). Past the end every read
/// returns zeros, so every input decodes to something.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace sv::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// An integer in [lo, hi].
  int range(int lo, int hi) { return lo + byte() % (hi - lo + 1); }
  /// A signed value in [-1, 1) from one byte.
  double unit() { return (static_cast<int>(byte()) - 128) / 128.0; }
  /// Eight raw bytes as a double (any bit pattern).
  double raw() {
    uint8_t b[8];
    for (uint8_t& x : b) x = byte();
    double d;
    std::memcpy(&d, b, sizeof d);
    return d;
  }
  bool flag() { return byte() & 1; }
  bool done() const { return pos_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace sv::fuzz

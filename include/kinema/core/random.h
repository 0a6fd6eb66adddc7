// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Pcg32: the PCG-XSH-RR 64/32 generator of O'Neill (2014), "PCG: A Family of Simple Fast
// Space-Efficient Statistically Good Algorithms for Random Number Generation". It uses only 64-bit
// integer arithmetic, so a seed gives the same sequence natively and in WebAssembly, bit for bit;
// the floating-point helpers below use only exact operations and keep that promise.
// It satisfies std::uniform_random_bit_generator, but std:: distributions differ between standard
// libraries (libstdc++ natively, libc++ in wasm): use the members here for reproducible runs.
#include <cstdint>

namespace kinema {

class Pcg32 {
 public:
  using result_type = std::uint32_t;

  /// The generator for `seed` on stream `stream` (any value; different streams never overlap).
  explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) noexcept {
    this->seed(seed, stream);
  }

  /// Restarts the sequence, as pcg32_srandom_r in the reference implementation.
  void seed(std::uint64_t seed, std::uint64_t stream) noexcept {
    state_ = 0u;
    increment_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }

  static constexpr result_type min() noexcept { return 0u; }
  static constexpr result_type max() noexcept { return 0xffffffffu; }
  result_type operator()() noexcept { return next_u32(); }

  /// The next 32 random bits.
  std::uint32_t next_u32() noexcept {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + increment_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((0u - rot) & 31u));
  }

  /// A uniform integer in [0, bound), without modulo bias (bound > 0).
  std::uint32_t bounded(std::uint32_t bound) noexcept {
    const std::uint32_t threshold = (0u - bound) % bound;
    for (;;) {
      const std::uint32_t r = next_u32();
      if (r >= threshold) return r % bound;
    }
  }

  /// A uniform double in [0, 1) with 53 random bits (two draws).
  double uniform() noexcept {
    const std::uint64_t hi = next_u32() >> 5u;  // 27 bits
    const std::uint64_t lo = next_u32() >> 6u;  // 26 bits
    return static_cast<double>((hi << 26u) | lo) * 0x1.0p-53;
  }

  /// A uniform double in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  /// A uniform float in [0, 1) with 24 random bits (one draw).
  float uniform_float() noexcept { return static_cast<float>(next_u32() >> 8u) * 0x1.0p-24f; }

  /// Advances the sequence by `delta` steps in O(log delta) (Brown 1994, as pcg32_advance_r).
  void advance(std::uint64_t delta) noexcept {
    std::uint64_t mult = 6364136223846793005ULL, plus = increment_, acc_mult = 1u, acc_plus = 0u;
    while (delta > 0) {
      if (delta & 1u) {
        acc_mult *= mult;
        acc_plus = acc_plus * mult + plus;
      }
      plus = (mult + 1u) * plus;
      mult *= mult;
      delta /= 2u;
    }
    state_ = acc_mult * state_ + acc_plus;
  }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t increment_ = 1;
};

}  // namespace kinema

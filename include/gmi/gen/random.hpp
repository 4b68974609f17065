#pragma once
// The generator's random stream: splitmix64 (Steele, Lea and Flood 2014), a portable, seedable
// 64-bit generator. Its numbers are the same on every compiler and standard library (the std
// distributions are not: std::uniform_real_distribution differs between libstdc++ and libc++), so
// generated families and every figure drawn from this stream are reproducible anywhere.

#include <cstdint>

namespace gmi::gen {

struct SplitMix64 {
  std::uint64_t state = 0;  // the seed; advanced by every draw

  // The next 64 random bits.
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1): the top 53 bits of next(), so every value is a multiple of 2^-53.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [-1, 1).
  double symmetric() { return 2 * uniform() - 1; }
};

}  // namespace gmi::gen

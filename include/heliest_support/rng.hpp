// Seeded, bit-reproducible random numbers: xoshiro256** (Blackman & Vigna) seeded through
// splitmix64, uniforms from the top 53 bits, normals by the Box-Muller transform. Written out here
// because std::normal_distribution is not specified identically across standard libraries.
//
// The one random-number generator of heliest: the simulator's sensor noise, the tests, the tools
// and the fuzzers all draw from it. It lives beside the library's headers (include/heliest_support/,
// on the include path of heliest::heliest) so that anything can use it without linking the
// simulator; it is not part of the installed estimation library. Its streams are fixed: seeded results (the simulator's
// runs, docs/results.md) depend on every bit of them.
#pragma once

#include <cmath>
#include <cstdint>

#include "heliest/common/constants.hpp"

namespace heliest_support {

inline std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  // One independent stream per (seed, stream): each sensor draws from its own, so changing one
  // sensor's rate leaves the other sensors' noise untouched.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t s = seed ^ (0xD1B54A32D192ED03ull * (stream + 1));
    for (auto& w : s_) w = splitmix64(s);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Raw 64-bit words, as a standard UniformRandomBitGenerator (for bit patterns and integer picks;
  // the std:: distributions are not used: they differ between standard libraries).
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type(0); }
  result_type operator()() { return next(); }

  // Uniform on (0, 1): never 0, so log() below is finite.
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  // Uniform on (a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double a = heliest::two_pi * uniform();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace heliest_support

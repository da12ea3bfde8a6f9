#pragma once
// C-MIGITS number formats (User's Guide ch. 6): F@S is a signed 32-bit binary-scaled fixed point
// with LSB 2^(S-31); DF@S the 64-bit form with LSB 2^(S-63). Encoding rounds to the nearest LSB
// (ties away from zero) and saturates at the format's range, reporting that it did.
#include <cmath>
#include <cstdint>
#include <limits>

#include "heliest/common/constants.hpp"
#include "heliest/common/time.hpp"

namespace heliest::can {

// Exact powers of two as constants (std::ldexp is not constexpr in C++17).
constexpr double pow2(int e) {
  double r = 1.0;
  for (; e > 0; --e) r *= 2.0;
  for (; e < 0; ++e) r *= 0.5;
  return r;
}

namespace detail {
// 2^e for e in [-128, 127] by table lookup: the scale factors are chosen at run time by field, and
// a loop per conversion would cost more than the rest of a decode.
struct Pow2Table {
  double v[256];
  constexpr Pow2Table() : v{} {
    for (int e = -128; e < 128; ++e) v[e + 128] = pow2(e);
  }
};
inline constexpr Pow2Table kPow2Table{};
inline double scale(int e) { return kPow2Table.v[e + 128]; }
}  // namespace detail

template <class Int>
struct Fixed {
  Int raw = 0;
  bool saturated = false;
};

// value (in the field's unit) -> F@S raw count. value must be finite.
inline Fixed<std::int32_t> to_f32(double value, int s) {
  const double scaled = value * detail::scale(31 - s);
  // Bounds are the half-LSB points past each end: beyond them rounding would leave the range.
  if (scaled >= 2147483647.5) return {std::numeric_limits<std::int32_t>::max(), true};
  if (scaled <= -2147483648.5) return {std::numeric_limits<std::int32_t>::min(), true};
  return {static_cast<std::int32_t>(std::lround(scaled)), false};
}

inline double from_f32(std::int32_t raw, int s) { return static_cast<double>(raw) * detail::scale(s - 31); }

// Angles on a circle (heading, roll, longitude) are wrapped into [-pi, pi) instead of saturated:
// 3.5 rad of heading is -2.78 rad, not pi. F@0 semicircles, returned as a raw count.
inline std::int32_t angle_to_f32_semicircles(double radians) {
  const double wrapped = std::remainder(radians, 2.0 * heliest::pi);  // [-pi, pi]
  const long long r = std::llround(wrapped / heliest::pi * detail::scale(31));
  if (r >= (1LL << 31)) return std::numeric_limits<std::int32_t>::min();  // +pi is -pi
  if (r < -(1LL << 31)) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(r);
}

// Non-circular angles in semicircles (latitude, pitch, angle increments): saturate.
inline Fixed<std::int32_t> radians_to_f32_semicircles(double radians, int s) {
  return to_f32(radians / heliest::pi, s);
}

inline double f32_semicircles_to_radians(std::int32_t raw, int s) { return from_f32(raw, s) * heliest::pi; }

// DF@S, value -> raw. Scaling by a power of two is exact, so only the rounding loses anything.
inline Fixed<std::int64_t> to_df64(double value, int s) {
  const double scaled = value * detail::scale(63 - s);
  // 2^63 is exact in double; the largest double below it is 2^63 - 1024, so no half-LSB bound is
  // needed: every double in (-2^63, 2^63) rounds to a representable count.
  if (scaled >= 9223372036854775808.0) return {std::numeric_limits<std::int64_t>::max(), true};
  if (scaled < -9223372036854775808.0) return {std::numeric_limits<std::int64_t>::min(), true};
  return {static_cast<std::int64_t>(std::llround(scaled)), false};
}

inline double from_df64(std::int64_t raw, int s) { return static_cast<double>(raw) * detail::scale(s - 63); }

// Message time tag: DF@20 seconds (GPS time of week when GPS time is valid, else time since
// power-up). Kept as the raw count so that no bit is lost: a double holds only 53 of its 63.
struct TimeTag {
  static constexpr int kScale = 20;
  static constexpr double kLsb = pow2(kScale - 63);  // 2^-43 s, about 0.11 ps

  std::int64_t raw = 0;

  double seconds() const { return from_df64(raw, kScale); }
  // Nearest count to s, saturated at +-2^20 s. s must be finite.
  static Fixed<std::int64_t> from_seconds(double s) { return to_df64(s, kScale); }

  // The nearest microsecond (ties up), in integers: whole seconds and the fraction apart, so that
  // nothing overflows (the fraction times 10^6 stays below 2^63) and no double is involved.
  constexpr TimeUs to_us() const {
    constexpr int kFracBits = 63 - kScale;  // 43
    const std::int64_t whole = raw >> kFracBits;  // floor, also for negative tags
    const auto frac = static_cast<std::uint64_t>(raw & ((std::int64_t{1} << kFracBits) - 1));
    const auto us = (frac * 1000000u + (std::uint64_t{1} << (kFracBits - 1))) >> kFracBits;
    return whole * us_per_second + static_cast<TimeUs>(us);
  }
  // The nearest count to t microseconds (ties up; a microsecond is not a whole number of counts).
  // |t| below 2^20 s. to_us(from_us(t)) == t.
  static constexpr TimeTag from_us(TimeUs t) {
    constexpr int kFracBits = 63 - kScale;
    const TimeUs whole = t >= 0 ? t / us_per_second : -((-t + us_per_second - 1) / us_per_second);  // floor
    const auto rem = static_cast<std::uint64_t>(t - whole * us_per_second);                          // [0, 10^6)
    const auto frac = ((rem << kFracBits) + 500000u) / 1000000u;
    TimeTag tag;
    tag.raw = whole * (std::int64_t{1} << kFracBits) + static_cast<std::int64_t>(frac);
    return tag;
  }
  friend bool operator==(TimeTag a, TimeTag b) { return a.raw == b.raw; }
  friend bool operator!=(TimeTag a, TimeTag b) { return a.raw != b.raw; }
};

}  // namespace heliest::can

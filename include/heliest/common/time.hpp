#pragma once
// The one time type of heliest: signed 64-bit integer microseconds on one clock (the sensor
// unit's, e.g. the C-MIGITS time tag unwrapped across GPS weeks). Every sample, the history, the
// Estimate and the outputs carry TimeUs; seconds appear only at the edges that print or integrate
// (a filter's dt). Signed, so that differences are ordinary arithmetic; 2^63 us is 292,000 years.

#include <cstdint>

namespace heliest {

using TimeUs = std::int64_t;

inline constexpr TimeUs us_per_second = 1000000;

/// Seconds of a time or a duration (for printing and for a filter's dt), computed in Scalar: a
/// float build (a Cortex-M4F's single-precision FPU) reaches no double arithmetic through it.
template <typename Scalar = double>
constexpr Scalar seconds(TimeUs t) {
  if constexpr (sizeof(Scalar) >= sizeof(TimeUs)) {
    return Scalar(t) * Scalar(1e-6);
  } else {
    // The magnitude in two 32-bit halves, each converted by the FPU (a 64-bit integer's conversion
    // is a library routine, on a Cortex-M4F one in software floating point); exact below 2^24 us.
    const bool negative = t < 0;
    const std::uint64_t m = negative ? std::uint64_t(0) - std::uint64_t(t) : std::uint64_t(t);
    const Scalar s =
        (Scalar(std::uint32_t(m >> 32)) * Scalar(4294967296.0) + Scalar(std::uint32_t(m))) * Scalar(1e-6);
    return negative ? -s : s;
  }
}

/// The nearest microsecond of s seconds (a duration or a time; round half away from zero).
constexpr TimeUs from_seconds(double s) {
  return s >= 0 ? TimeUs(s * 1e6 + 0.5) : -TimeUs(-s * 1e6 + 0.5);
}

}  // namespace heliest

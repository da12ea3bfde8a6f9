#pragma once
// The one time type of heliest: signed 64-bit integer microseconds on one clock (the sensor
// unit's, e.g. the C-MIGITS time tag unwrapped across GPS weeks). Every sample, the history, the
// Estimate and the outputs carry TimeUs; seconds appear only at the edges that print or integrate
// (a filter's dt). Signed, so that differences are ordinary arithmetic; 2^63 us is 292,000 years.

#include <cstdint>

namespace heliest {

using TimeUs = std::int64_t;

inline constexpr TimeUs us_per_second = 1000000;

/// Seconds of a time or a duration (for printing and for a filter's dt).
template <typename Scalar = double>
constexpr Scalar seconds(TimeUs t) {
  return Scalar(double(t) * 1e-6);
}

/// The nearest microsecond of s seconds (a duration or a time; round half away from zero).
constexpr TimeUs from_seconds(double s) {
  return s >= 0 ? TimeUs(s * 1e6 + 0.5) : -TimeUs(-s * 1e6 + 0.5);
}

}  // namespace heliest

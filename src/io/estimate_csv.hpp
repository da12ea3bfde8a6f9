#pragma once
// Estimate -> CSV row: the one schema for estimates in CSV (docs/can-frames.md, "Estimate CSV"),
// written by heliest-run (time[s] then the estimate's columns), heliest-sim (its own t[s] and
// truth columns, then these with the prefix est_) and heliest-soak --csv. Units in the header
// (name[unit]); mode and flags are integers; absent values are empty fields. %.9g: equal runs give
// byte-identical files.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "heliest/common/time.hpp"
#include "heliest/estimator/estimate.hpp"

namespace heliest::io {

// In order. mode: EstimatorMode (0 waiting for attitude, 1 waiting for position, 2 navigating);
// q1..q4: the JPL quaternion, navigation to body, q4 scalar; p, q, r: bias-corrected body rate;
// sd_*: square roots of the covariance diagonals; flags_now: the EstimatorFlag bits of conditions
// present at this step; flags_latched: those that have happened since start (docs/estimator.md).
inline constexpr std::array<const char*, 34> kEstimateColumns = {
    "mode",          "phi[rad]",         "theta[rad]",       "psi[rad]",         "north[m]",
    "east[m]",       "down[m]",          "vn[m/s]",          "ve[m/s]",          "vd[m/s]",
    "q1",            "q2",               "q3",               "q4",               "p[rad/s]",
    "q[rad/s]",      "r[rad/s]",         "bias_p[rad/s]",    "bias_q[rad/s]",    "bias_r[rad/s]",
    "sd_dtheta_x[rad]", "sd_dtheta_y[rad]", "sd_dtheta_z[rad]", "sd_bias_p[rad/s]", "sd_bias_q[rad/s]",
    "sd_bias_r[rad/s]", "sd_north[m]",   "sd_east[m]",       "sd_down[m]",       "sd_vn[m/s]",
    "sd_ve[m/s]",    "sd_vd[m/s]",       "flags_now",        "flags_latched"};

// The estimate's column names, each with `prefix`, each after a comma (",est_mode,est_phi[rad]...").
inline std::string estimate_columns(const char* prefix = "") {
  std::string h;
  for (const char* c : kEstimateColumns) h += std::string(",") + prefix + c;
  return h;
}

// heliest-run's header: the estimate's time, then its columns.
inline std::string estimate_csv_header() { return "time[s]" + estimate_columns() + "\n"; }

namespace detail {
// printf's "%.9g" and "%llu" appended, through std::to_chars: the same text as printf's in the C
// locale (general format, precision 9; "inf" and "nan" with their signs), without printf's format
// parsing and multi-precision digits (heliest-sim writes some 120 numbers per row).
inline void append_number(std::string& s, double v) {
  char b[32];
  const std::to_chars_result r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 9);
  s.append(b, static_cast<std::size_t>(r.ptr - b));
}
inline void append_number(std::string& s, unsigned long long v) {
  char b[24];
  const std::to_chars_result r = std::to_chars(b, b + sizeof b, v);
  s.append(b, static_cast<std::size_t>(r.ptr - b));
}
// The number as a field after a comma.
inline void put(std::string& s, double v) {
  s += ',';
  append_number(s, v);
}
inline void put(std::string& s, unsigned long long v) {
  s += ',';
  append_number(s, v);
}
}  // namespace detail

// Appends the estimate's fields, each after a comma.
template <typename Scalar>
void append_estimate_fields(std::string& s, const Estimate<Scalar>& e) {
  using detail::put;
  put(s, static_cast<unsigned long long>(e.mode));
  for (Scalar v : {e.euler.phi, e.euler.theta, e.euler.psi}) put(s, double(v));
  for (int i = 0; i < 3; ++i) put(s, double(e.position[i]));
  for (int i = 0; i < 3; ++i) put(s, double(e.velocity[i]));
  for (int i = 0; i < 4; ++i) put(s, double(e.attitude.coeffs()(i)));
  for (int i = 0; i < 3; ++i) put(s, double(e.rate[i]));
  for (int i = 0; i < 3; ++i) put(s, double(e.gyro_bias[i]));
  for (int i = 0; i < 6; ++i) put(s, std::sqrt(std::max(0.0, double(e.attitude_variance(i)))));
  for (int i = 0; i < 6; ++i) put(s, std::sqrt(std::max(0.0, double(e.translation_variance(i)))));
  put(s, static_cast<unsigned long long>(e.flags_now));
  put(s, static_cast<unsigned long long>(e.flags_latched));
}

// Appends empty fields where an estimate is absent.
inline void append_no_estimate(std::string& s) { s.append(kEstimateColumns.size(), ','); }

// A time in seconds with six decimals, printed from the integer microseconds (exact).
inline std::string seconds_text(TimeUs t) {
  char b[32];
  const unsigned long long a = t < 0 ? 0ULL - static_cast<unsigned long long>(t) : static_cast<unsigned long long>(t);
  std::snprintf(b, sizeof b, "%s%llu.%06llu", t < 0 ? "-" : "", a / 1000000ULL, a % 1000000ULL);
  return b;
}

// heliest-run's row: the estimate's time in seconds, then its fields.
template <typename Scalar>
std::string estimate_csv_row(const Estimate<Scalar>& e) {
  std::string s = seconds_text(static_cast<TimeUs>(e.time_us));
  append_estimate_fields(s, e);
  s += '\n';
  return s;
}

}  // namespace heliest::io

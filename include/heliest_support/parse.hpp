// The one number parser of heliest's programs and file readers: the simulator's options (through
// CLI11, heliest_sim/cli.hpp), scenario files and fault specs, the tools' options (src/io/cli.hpp,
// --origin), the sensor CSV. The whole text must be one number, so that "1e999", "nan", "3x", " 3"
// or "" are refused, not half-read. Support code beside the library (include/heliest_support/),
// not part of the installed estimation library.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Core>

namespace heliest_support {

/// A finite decimal number (strtod syntax), the whole of s.
inline bool parse_finite(const std::string& s, double& v) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (errno != 0 || !end || *end != '\0' || !std::isfinite(x)) return false;
  v = x;
  return true;
}

/// A non-negative decimal integer that fits 64 bits, the whole of s (no sign, no spaces).
inline bool parse_u64(const std::string& s, std::uint64_t& v) {
  if (s.empty() || s[0] < '0' || s[0] > '9') return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(s.c_str(), &end, 10);
  if (errno != 0 || !end || *end != '\0') return false;
  v = static_cast<std::uint64_t>(x);
  return true;
}

/// A decimal integer that fits a signed 64 bits, the whole of s: an optional '-', then digits (no
/// '+', no spaces). The most negative value, -2^63, is refused with the rest beyond +-(2^63 - 1).
inline bool parse_i64(const std::string& s, std::int64_t& v) {
  const bool negative = !s.empty() && s[0] == '-';
  std::uint64_t magnitude = 0;
  if (!parse_u64(negative ? s.substr(1) : s, magnitude) ||
      magnitude > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    return false;
  v = negative ? -static_cast<std::int64_t>(magnitude) : static_cast<std::int64_t>(magnitude);
  return true;
}

/// Three finite numbers separated by commas ("X,Y,Z"), nothing else.
inline bool parse_vec3(const std::string& s, Eigen::Vector3d& v) {
  std::stringstream ss(s);
  std::string a, b, c, rest;
  if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',') || !std::getline(ss, c, ',')) return false;
  if (std::getline(ss, rest, ',') || (!s.empty() && s.back() == ',')) return false;
  Eigen::Vector3d x;
  if (!parse_finite(a, x.x()) || !parse_finite(b, x.y()) || !parse_finite(c, x.z())) return false;
  v = x;
  return true;
}

}  // namespace heliest_support

#pragma once
// The one parser of a geodetic origin on a command line, "LAT,LON,ALT" in degrees and metres
// (heliest-run --origin, heliest-sim --origin): latitude within +-90, longitude within +-180,
// finite altitude, nothing after. Header-only, so that the simulator can use it without the io library.
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "heliest_support/parse.hpp"  // the one number parser

namespace heliest::io {

inline constexpr const char* kOriginHelp = "LAT,LON,ALT in degrees and metres";

// {latitude deg, longitude deg, altitude m}, or nothing when v is not such a triple.
inline std::optional<std::array<double, 3>> parse_origin_deg(const std::string& v) {
  Eigen::Vector3d g;
  if (!heliest_support::parse_vec3(v, g) || !(std::abs(g.x()) <= 90) || !(std::abs(g.y()) <= 180)) return std::nullopt;
  return std::array<double, 3>{g.x(), g.y(), g.z()};
}

}  // namespace heliest::io

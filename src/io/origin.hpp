#pragma once
// The one parser of a geodetic origin on a command line, "LAT,LON,ALT" in degrees and metres
// (heliest-run --origin, heliest-sim --origin): latitude within +-90, longitude within +-180,
// finite altitude, nothing after. Header-only, so that the simulator can use it without the io library.
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace heliest::io {

inline constexpr const char* kOriginHelp = "LAT,LON,ALT in degrees and metres";

// {latitude deg, longitude deg, altitude m}, or nothing when v is not such a triple.
inline std::optional<std::array<double, 3>> parse_origin_deg(const std::string& v) {
  double lat = 0, lon = 0, alt = 0;
  char extra = 0;
  if (std::sscanf(v.c_str(), "%lf,%lf,%lf%c", &lat, &lon, &alt, &extra) != 3) return std::nullopt;
  if (!(std::abs(lat) <= 90) || !(std::abs(lon) <= 180) || !std::isfinite(alt)) return std::nullopt;
  return std::array<double, 3>{lat, lon, alt};
}

}  // namespace heliest::io

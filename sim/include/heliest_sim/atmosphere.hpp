// International Standard Atmosphere, troposphere (valid below 11 km).
#pragma once

#include <algorithm>
#include <cmath>

#include "heliest/common/constants.hpp"

namespace heliest_sim {

// Air density (kg/m^3) at geometric altitude h (m) above mean sea level: rho0 (T/T0)^(g/(L R) - 1).
inline double isa_density(double h) {
  constexpr double kRho0 = 1.225, kT0 = 288.15, kLapse = 0.0065;
  constexpr double kExponent = heliest::g0 / (kLapse * 287.05287) - 1.0;  // 4.2559
  const double t = kT0 - kLapse * std::clamp(h, -1000.0, 11000.0);
  return kRho0 * std::pow(t / kT0, kExponent);
}

}  // namespace heliest_sim

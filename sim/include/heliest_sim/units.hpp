// US customary -> SI conversion factors of the simulator's aircraft data, in one place (exact
// definitions where they exist). pi, degree and g0 are heliest's (heliest/common/constants.hpp).
#pragma once

#include "heliest/common/constants.hpp"

namespace heliest_sim::units {

inline constexpr double kFoot = 0.3048;                 // m, exact
inline constexpr double kInch = 0.0254;                 // m, exact
inline constexpr double kPoundForce = 4.4482216152605;  // N, exact (lbf = 0.45359237 kg * g0)
inline constexpr double kSlug = kPoundForce / kFoot;    // kg (lbf s^2 / ft) = 14.5939...
inline constexpr double kSquareFoot = kFoot * kFoot;    // m^2
inline constexpr double kSlugFootSquared = kSlug * kFoot * kFoot;  // kg m^2 = 1.35582...
inline constexpr double kRpm = heliest::two_pi / 60.0;  // rad/s

}  // namespace heliest_sim::units

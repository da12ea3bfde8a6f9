#pragma once
// What the Estimator concludes when aiding sensors fail together (docs/estimator.md, "Faults and
// health"). Two sensors that fail together point at what they share. Inclinometers and compass
// share only the attitude; an attitude sensor and GPS share it too (a tilt error puts gravity into
// the accelerometers' integral). So either pair suspects the attitude: the gyros (a bias jump) are
// the likelier culprit than two sensors at once, and the attitude and bias covariance is re-opened;
// with GPS among them the translational covariance is re-opened too, wide enough for the last GPS
// innovation. The still failed sensors then pass the gate and recover by the usual rule. A sensor
// failing alone is taken to be at fault.

#include <algorithm>
#include <cstdint>

#include "heliest/math/types.hpp"

namespace heliest {

enum class Suspect : std::uint8_t { none, attitude, attitude_and_translation };

/// Which states to re-open, given which aiding sensors are failed now.
constexpr Suspect suspect(bool inclinometer_failed, bool compass_failed, bool gps_failed) {
  if (gps_failed && (inclinometer_failed || compass_failed)) return Suspect::attitude_and_translation;
  return inclinometer_failed && compass_failed ? Suspect::attitude : Suspect::none;
}

/// The re-opened translational covariance diagonal: at least the initial one d, and wide enough for
/// the last GPS innovation z: position z^2, velocity z^2 / tau^2 with tau the time since the last
/// fused fix, at least 1 s.
template <typename Scalar>
Vector6<Scalar> reopened_translation(Vector6<Scalar> d, const Vector3<Scalar>& z, Scalar since_fix_s) {
  const Scalar tau = std::max(Scalar(1), since_fix_s);
  d.template head<3>() = d.template head<3>().cwiseMax(z.cwiseAbs2());
  d.template tail<3>() = d.template tail<3>().cwiseMax(z.cwiseAbs2() / (tau * tau));
  return d;
}

}  // namespace heliest

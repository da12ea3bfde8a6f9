#pragma once
// Measurement sigmas that follow the disturbance of a vector sensor, for the vector updates
// (attitude_filter_vectors.hpp). Pure functions, float and double, no heap.
//
// Accelerometer. The specific force measured is f = f_n + d, f_n = a_nav - g_n the predicted one
// and d whatever acceleration the prediction lacks (manoeuvres, vibration). A d of size |d| < |f_n|
// turns the apparent vertical by at most asin(|d| / |f_n|) (d tangent to the sphere |d| about f_n;
// atan(|d| / |f_n|) when d is perpendicular to f_n), about |d| / |f_n| rad for small d. The filter
// sees |d| only through the norm: | |f| - |f_n| | <= |d| (triangle inequality), equal when d is along
// f_n. So gravity_sigma inflates the direction sigma by the tilt a disturbance of the measured size
// can cause,
//   sigma = hypot(sigma0, gain d / |f_n|),  d = | |f_body| - |f_n| |,
// gain 1 being exactly "the sine of the largest tilt of a disturbance of size d". It is a weight,
// not a bound: a disturbance perpendicular to f_n changes the norm only to second order
// (|d|^2 / (2 |f_n|)) while tilting by atan(|d| / |f_n|), so no function of the norm can bound the
// tilt of every sample (a steady turn is the case; a_nav, the vehicle's acceleration, is the
// answer). For disturbances of random direction (vibration), the tilt's mean square is twice
// (d / |f_n|)^2's to first order (tilt = |d| sin(phi) / |f_n|, norm change |d| cos(phi), phi
// uniform on the sphere: E sin^2 = 2/3, E cos^2 = 1/3): gain sqrt(2) makes sigma the tilt's RMS.
//
// Magnetometer. A field disturbed by iron or currents shows as a norm and a dip unlike the
// reference's: field_sigma adds both, in quadrature,
//   sigma = sqrt(sigma0^2 + (gain_strength (|m| / |m_ref| - 1))^2 + (gain_dip (dip - dip_ref))^2),
// the dip (rad, positive down: NED z) of the measured field taken in nav axes with the estimate q.
// A disturbance turning the field within its vertical plane changes the dip one for one, so
// gain_dip 1 charges such a turn in full to the direction sigma.
//
// Degenerate input: a zero |f_n| or |m_ref| gives +infinity (the direction carries no information;
// the updates refuse a non-finite sigma as non_finite_input); NaN input gives NaN.

#include <cmath>
#include <limits>

#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// The tilt (rad) a disturbance of the measured size can cause (see above): gain d / |f_n|, the
/// part the accelerometer's direction sigma is inflated by. f_body: measured specific force, body
/// axes; f_nav_pred: the predicted one (any frame: only its norm is used), same unit.
template <typename Scalar>
Scalar gravity_disturbance(const Vector3<Scalar>& f_body, const Vector3<Scalar>& f_nav_pred, Scalar gain) {
  const Scalar n_pred = f_nav_pred.norm();
  if (!(n_pred > Scalar(0))) return std::isnan(n_pred) ? n_pred : std::numeric_limits<Scalar>::infinity();
  return gain * std::fabs(f_body.norm() - n_pred) / n_pred;
}

/// The accelerometer direction sigma (rad) inflated by the measured non-gravitational
/// acceleration: hypot(sigma0, gravity_disturbance).
template <typename Scalar>
Scalar gravity_sigma(Scalar sigma0, const Vector3<Scalar>& f_body, const Vector3<Scalar>& f_nav_pred, Scalar gain) {
  return std::hypot(sigma0, gravity_disturbance(f_body, f_nav_pred, gain));
}

/// The dip (rad, in [-pi/2, pi/2], positive down) of a field vector given in nav axes (NED).
template <typename Scalar>
Scalar dip_of(const Vector3<Scalar>& m_nav) {
  return std::atan2(m_nav.z(), std::hypot(m_nav.x(), m_nav.y()));
}

/// The dip (rad, positive down) of the body-axes field m_body seen from attitude q: that of
/// R(q) m_body. Defined at every attitude (no Euler angles).
template <typename Scalar>
Scalar magnetic_dip(const Quaternion<Scalar>& q, const Vector3<Scalar>& m_body) {
  return dip_of<Scalar>(q.body_to_nav() * m_body);
}

/// The field's departure from the reference (rad) in strength and dip (see above), the part the
/// magnetometer's direction sigma is inflated by. m_body: measured field, body axes; m_nav_ref:
/// reference, NED, same unit.
template <typename Scalar>
Scalar field_disturbance(const Vector3<Scalar>& m_body, const Quaternion<Scalar>& q, const Vector3<Scalar>& m_nav_ref,
                         Scalar gain_strength, Scalar gain_dip) {
  const Scalar n_ref = m_nav_ref.norm();
  if (!(n_ref > Scalar(0))) return std::isnan(n_ref) ? n_ref : std::numeric_limits<Scalar>::infinity();
  const Scalar strength = gain_strength * (m_body.norm() / n_ref - Scalar(1));
  const Scalar dip = gain_dip * (magnetic_dip(q, m_body) - dip_of(m_nav_ref));
  return std::hypot(strength, dip);
}

/// The magnetometer direction sigma (rad): hypot(sigma0, field_disturbance).
template <typename Scalar>
Scalar field_sigma(Scalar sigma0, const Vector3<Scalar>& m_body, const Quaternion<Scalar>& q,
                   const Vector3<Scalar>& m_nav_ref, Scalar gain_strength, Scalar gain_dip) {
  return std::hypot(sigma0, field_disturbance(m_body, q, m_nav_ref, gain_strength, gain_dip));
}

}  // namespace heliest

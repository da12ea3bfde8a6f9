#pragma once
// The one conversion of heliest from a real IMU's vectors to the paper's attitude-sensor angles:
// roll and pitch from the specific force (the accelerometer as an inclinometer), and the
// tilt-compensated heading from the magnetic field (the magnetometer as a compass). Pure functions,
// float and double, no heap, no exceptions; a degenerate input gives a status, never a NaN.
//
// Conventions (docs/conventions.md): body front-right-down, navigation north-east-down, body_to_nav
// R = Rz(psi) Ry(theta) Rx(phi), gravity g_n = [0, 0, +g].
//
// Tilt. At rest the specific force is f_n = a_n - g_n = [0, 0, -g], so in body axes
//   f_b = R^T f_n = g [sin(theta), -cos(theta) sin(phi), -cos(theta) cos(phi)],
// hence phi = atan2(-f_y, -f_z) and theta = atan2(f_x, hypot(f_y, f_z)) (theta in [-pi/2, pi/2]).
// Only the direction is used: |f| need not be g. Under acceleration the "tilt" is that of the
// apparent vertical (the same limitation as the paper's pendulum inclinometers).
//
// Heading. With the Earth's field m_n = [H cos(psi_m), ... ] about magnetic north, undoing roll and
// pitch, m_h = Ry(theta) Rx(phi) m_b = Rz(psi)^T m_n, whose horizontal part is H [cos(psi_m),
// -sin(psi_m)]: psi_m = atan2(-m_h,y, m_h,x) with
//   m_h,x = cos(theta) m_x + sin(theta) (sin(phi) m_y + cos(phi) m_z),
//   m_h,y = cos(phi) m_y - sin(phi) m_z.
// True heading psi = psi_m + declination (declination east positive), wrapped into [-pi, pi).
//
// No singular parametrisation is hidden: the two places where the angles are not defined are
// reported.
// - Tilt near pitch +-90 deg: roll is the angle of (f_y, f_z), undefined when that projection
//   vanishes; below min_tilt_projection (a fraction of |f|, default sin(1 deg) from the vertical,
//   i.e. |pitch| above 89 deg) tilt_from_specific_force returns Status::degenerate_vector. Pitch
//   itself stays well defined there, but roll and yaw are then one rotation (gimbal lock): the
//   paper's inclinometer/compass measurement model has no information to give.
// - Heading when the field is (nearly) along the tilt-compensated vertical: the horizontal part
//   below min_horizontal_field (a fraction of |m|, default sin(1 deg); near the magnetic poles, or
//   a sensor reading garbage) gives Status::degenerate_vector.
// A zero vector, or a vector with a NaN or Inf component, gives Status::degenerate_vector or
// Status::non_finite_input; the outputs are then left untouched.

#include <cmath>
#include <limits>

#include "heliest/common/constants.hpp"
#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/math/euler.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// sin(1 deg): the default for both degeneracy thresholds (fractions of the vector's norm).
template <typename Scalar>
constexpr Scalar vector_sensor_min_fraction() { return Scalar(0.017452406437283512); }

template <typename Scalar>
struct Tilt {
  Scalar roll = Scalar(0);   ///< phi, rad, in [-pi, pi]
  Scalar pitch = Scalar(0);  ///< theta, rad, in [-pi/2, pi/2]
};

/// Roll and pitch from a specific force vector in body axes (any unit). Status::ok, or
/// non_finite_input (a NaN or Inf component), or degenerate_vector (zero or subnormal norm, or the
/// projection on the body y-z plane below min_tilt_projection |f|: |pitch| within
/// asin(min_tilt_projection) of 90 deg). On failure `out` is unchanged.
template <typename Scalar>
Status tilt_from_specific_force(const Vector3<Scalar>& f, Tilt<Scalar>& out,
                                Scalar min_tilt_projection = vector_sensor_min_fraction<Scalar>()) {
  if (!is_finite(f)) return Status::non_finite_input;
  // Scaled by the largest component first: no overflow or underflow in the norms below.
  const Scalar m = f.cwiseAbs().maxCoeff();
  if (!(m >= std::numeric_limits<Scalar>::min())) return Status::degenerate_vector;
  const Vector3<Scalar> u = f / m;
  const Scalar yz = std::hypot(u.y(), u.z());
  if (!(yz > min_tilt_projection * u.norm())) return Status::degenerate_vector;
  out.roll = std::atan2(-u.y(), -u.z());
  out.pitch = std::atan2(u.x(), yz);
  return Status::ok;
}

/// The magnetic heading psi_m (rad, in [-pi, pi)) of a body-axes field (any unit, calibrated) at
/// the given roll and pitch, plus the declination (rad, east positive): the true heading.
/// Status::ok, non_finite_input (NaN/Inf in the field, the angles or the declination), or
/// degenerate_vector (zero field, or its horizontal part below min_horizontal_field |m|). On
/// failure `yaw` is unchanged.
template <typename Scalar>
Status heading_from_magnetic_field(const Vector3<Scalar>& m_body, Scalar roll, Scalar pitch, Scalar declination,
                                   Scalar& yaw,
                                   Scalar min_horizontal_field = vector_sensor_min_fraction<Scalar>()) {
  if (!is_finite(m_body) || !std::isfinite(roll) || !std::isfinite(pitch) || !std::isfinite(declination))
    return Status::non_finite_input;
  const Scalar mx = m_body.cwiseAbs().maxCoeff();
  if (!(mx >= std::numeric_limits<Scalar>::min())) return Status::degenerate_vector;
  const Vector3<Scalar> m = m_body / mx;
  const Scalar sf = std::sin(roll), cf = std::cos(roll), st = std::sin(pitch), ct = std::cos(pitch);
  const Scalar hx = ct * m.x() + st * (sf * m.y() + cf * m.z());
  const Scalar hy = cf * m.y() - sf * m.z();
  if (!(std::hypot(hx, hy) > min_horizontal_field * m.norm())) return Status::degenerate_vector;
  yaw = wrap_pi(std::atan2(-hy, hx) + declination);
  return Status::ok;
}

/// The heading's sensitivity to the attitude error when the roll and pitch used to compensate it
/// are the estimate's own (held fixed): with the true attitude R = R_hat exp([delta x]) the body
/// field is m_b + m_b x delta to first order, the levelled field h = Ry(pitch) Rx(roll) m_b moves by
/// T [m_b x] delta, and psi = atan2(-h_y, h_x) by [h_y, -h_x, 0] / (h_x^2 + h_y^2) times that. The
/// row (d psi / d delta, body axes) replaces the Euler yaw's in the update: a roll or pitch error
/// then shows in the heading as the field's dip makes it, instead of being fed back as a yaw error.
/// Status as heading_from_magnetic_field (the same degenerate cases); `row` untouched on failure.
template <typename Scalar>
Status heading_jacobian(const Vector3<Scalar>& m_body, Scalar roll, Scalar pitch, Vector3<Scalar>& row,
                        Scalar min_horizontal_field = vector_sensor_min_fraction<Scalar>()) {
  if (!is_finite(m_body) || !std::isfinite(roll) || !std::isfinite(pitch)) return Status::non_finite_input;
  const Scalar mx = m_body.cwiseAbs().maxCoeff();
  if (!(mx >= std::numeric_limits<Scalar>::min())) return Status::degenerate_vector;
  const Vector3<Scalar> m = m_body / mx;  // psi depends on the direction only
  const Scalar sf = std::sin(roll), cf = std::cos(roll), st = std::sin(pitch), ct = std::cos(pitch);
  Matrix3<Scalar> T;  // Ry(pitch) Rx(roll)
  T << ct, st * sf, st * cf, Scalar(0), cf, -sf, -st, ct * sf, ct * cf;
  const Vector3<Scalar> h = T * m;
  const Scalar h2 = h.x() * h.x() + h.y() * h.y();
  if (!(std::sqrt(h2) > min_horizontal_field * m.norm())) return Status::degenerate_vector;
  Matrix3<Scalar> mx_cross;
  mx_cross << Scalar(0), -m.z(), m.y(), m.z(), Scalar(0), -m.x(), -m.y(), m.x(), Scalar(0);
  const Eigen::Matrix<Scalar, 1, 3> dpsi_dh(h.y() / h2, -h.x() / h2, Scalar(0));
  row = (dpsi_dh * T * mx_cross).transpose();
  return Status::ok;
}

/// Convenience: the tilt and the true heading from both vectors at once (the tilt from the
/// specific force compensates the field). Status as the two functions above, tilt first.
template <typename Scalar>
Status attitude_from_vectors(const Vector3<Scalar>& f, const Vector3<Scalar>& m_body, Scalar declination,
                             Euler<Scalar>& out) {
  Tilt<Scalar> t;
  if (const Status s = tilt_from_specific_force(f, t); s != Status::ok) return s;
  Scalar yaw = Scalar(0);
  if (const Status s = heading_from_magnetic_field(m_body, t.roll, t.pitch, declination, yaw); s != Status::ok)
    return s;
  out = Euler<Scalar>{t.roll, t.pitch, yaw};
  return Status::ok;
}

}  // namespace heliest

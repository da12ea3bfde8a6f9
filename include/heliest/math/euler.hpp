#pragma once
// Euler angles in the paper's order (section 2): rotate about x by phi (roll), then about y by theta
// (pitch), then about z by psi (yaw). Body-to-navigation matrix R = Rz(psi) Ry(theta) Rx(phi), i.e.
// C(q) = R^T. Navigation frame north-east-down, body x nose, y right wing, z down.

#include <cmath>
#include <limits>

#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// Roll phi, pitch theta, yaw psi (rad). Stored in that order: x, y, z rotation.
template <typename Scalar>
struct Euler {
  Scalar phi = Scalar(0);
  Scalar theta = Scalar(0);
  Scalar psi = Scalar(0);
};

/// The one angle wrap of heliest (library, simulator, tools): a wrapped into [-pi, pi), where pi is
/// Scalar(heliest::pi) (so +pi maps to -pi, and -pi stays). The result is congruent to a modulo
/// 2 pi exactly, without rounding (std::remainder is exact), so an angle already inside is returned
/// unchanged, bit for bit, however small or near +-pi. NaN stays NaN; an infinity gives NaN.
template <typename Scalar>
Scalar wrap_pi(Scalar a) {
  const Scalar two_pi = Scalar(heliest::two_pi), pi = two_pi / Scalar(2);
  a = std::remainder(a, two_pi);  // in [-pi, pi]
  return a >= pi ? a - two_pi : a;
}

/// The JPL quaternion of an attitude given as Euler angles: q = q_x(phi) (x) q_y(theta) (x) q_z(psi),
/// so that C(q) = Rx^T Ry^T Rz^T.
template <typename Scalar>
Quaternion<Scalar> quaternion_from_euler(const Euler<Scalar>& e) {
  const Scalar cf = std::cos(e.phi / 2), sf = std::sin(e.phi / 2);
  const Scalar ct = std::cos(e.theta / 2), st = std::sin(e.theta / 2);
  const Scalar cp = std::cos(e.psi / 2), sp = std::sin(e.psi / 2);
  const Quaternion<Scalar> qx(sf, 0, 0, cf), qy(0, st, 0, ct), qz(0, 0, sp, cp);
  return (qx * qy * qz).canonical();
}

/// Euler angles of a body-to-navigation matrix R = Rz Ry Rx. Pitch in [-pi/2, pi/2]; at the gimbal
/// lock (|theta| = pi/2) roll and yaw are not separable and roll is set to 0.
template <typename Scalar>
Euler<Scalar> euler_from_body_to_nav(const Matrix3<Scalar>& R) {
  Euler<Scalar> e;
  const Scalar s = -R(2, 0);
  e.theta = std::asin(s > Scalar(1) ? Scalar(1) : (s < Scalar(-1) ? Scalar(-1) : s));
  const Scalar cos_theta = std::sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  if (cos_theta > Scalar(16) * std::numeric_limits<Scalar>::epsilon()) {
    e.phi = std::atan2(R(2, 1), R(2, 2));
    e.psi = std::atan2(R(1, 0), R(0, 0));
  } else {
    e.phi = Scalar(0);
    e.psi = std::atan2(-R(0, 1), R(1, 1));
  }
  return e;
}

template <typename Scalar>
Euler<Scalar> euler_from_quaternion(const Quaternion<Scalar>& q) {
  return euler_from_body_to_nav<Scalar>(q.body_to_nav());
}

/// d(phi, theta, psi) / d(delta-theta) for the error convention q = dq(delta-theta) (x) q_hat, i.e.
/// R_true = R_hat (I + [delta-theta x]): a small rotation in body axes. These are the rows of the
/// Euler-rate kinematics (phi_dot, theta_dot, psi_dot) = E(phi, theta) w_body.
template <typename Scalar>
Matrix3<Scalar> euler_jacobian(const Euler<Scalar>& e) {
  const Scalar sf = std::sin(e.phi), cf = std::cos(e.phi);
  const Scalar ct = std::cos(e.theta), tt = std::tan(e.theta);
  Matrix3<Scalar> E;
  E << Scalar(1), sf * tt, cf * tt,
       Scalar(0), cf, -sf,
       Scalar(0), sf / ct, cf / ct;
  return E;
}

}  // namespace heliest

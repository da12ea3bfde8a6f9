#pragma once
// Second-order quaternion propagation (eq. 10) and its delta-theta form.
//
//   q_k = ( exp(1/2 Omega(w_avg) dt) + (Omega(w_k) Omega(w_{k-1}) - Omega(w_{k-1}) Omega(w_k)) dt^2/48 ) q_{k-1}
//
// with w_avg = (w_k + w_{k-1})/2 (eq. 12). Since Omega(w)^2 = -|w|^2 I, the exponential is
// cos(theta/2) I + (dt/2) f1(theta/2) Omega(w_avg), theta = |w_avg| dt. The commutator is the second
// Magnus term for a rate that varies linearly over the step: exact for constant rate, and it removes
// the coning error of the first-order step.

#include <cmath>

#include "heliest/math/kernels.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/skew.hpp"

namespace heliest {

/// exp(1/2 Omega(w) dt): the exact propagation matrix for a constant rate w.
template <typename Scalar>
Matrix4<Scalar> quaternion_exp_matrix(const Vector3<Scalar>& omega, Scalar dt) {
  const Scalar half = omega.norm() * dt / Scalar(2);
  return Matrix4<Scalar>::Identity() * std::cos(half) + Omega(omega) * (dt / Scalar(2) * kernels::f1(half));
}

/// Eq. 10: propagates q from t_{k-1} to t_k given the (bias-corrected) rates at both ends, then
/// renormalises (the truncated commutator term is not exactly norm preserving).
///
/// Evaluated without 4 x 4 matrices: Omega is linear and Omega(a) Omega(b) - Omega(b) Omega(a) =
/// 2 Omega(b x a), so the matrix of eq. 10 is cos(|w_avg| dt / 2) I + Omega(v) with
/// v = f1(|w_avg| dt / 2) w_avg dt / 2 + (w_prev x w_now) dt^2 / 24, and one Omega(v) q is applied
/// (tests/attitude/test_propagation.cpp checks it against the matrices).
template <typename Scalar>
Quaternion<Scalar> propagate_quaternion(const Quaternion<Scalar>& q, const Vector3<Scalar>& omega_prev,
                                        const Vector3<Scalar>& omega_now, Scalar dt) {
  const Vector3<Scalar> omega_avg = (omega_now + omega_prev) / Scalar(2);
  const Scalar half = omega_avg.norm() * dt / Scalar(2);
  const Vector3<Scalar> v =
      omega_avg * (dt / Scalar(2) * kernels::f1(half)) + omega_prev.cross(omega_now) * (dt * dt / Scalar(24));
  const Scalar cos_half = std::cos(half);
  const Vector4<Scalar>& c = q.coeffs();
  const Vector3<Scalar> cv = c.template head<3>();
  Vector4<Scalar> out;
  out.template head<3>() = cv * cos_half - v.cross(cv) + v * c(3);  // Omega(v) q: skew(v) = -[v x]
  out(3) = c(3) * cos_half - v.dot(cv);
  return Quaternion<Scalar>(out).normalized();
}

/// The first-order step (no commutator): exp(1/2 Omega(w_avg) dt) q. For comparison and tests.
template <typename Scalar>
Quaternion<Scalar> propagate_quaternion_first_order(const Quaternion<Scalar>& q, const Vector3<Scalar>& omega_prev,
                                                    const Vector3<Scalar>& omega_now, Scalar dt) {
  const Vector3<Scalar> omega_avg = (omega_now + omega_prev) / Scalar(2);
  return Quaternion<Scalar>(quaternion_exp_matrix(omega_avg, dt) * q.coeffs()).normalized();
}

}  // namespace heliest

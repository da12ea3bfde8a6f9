#pragma once
// The coupled filter's GPS and yaw measurement models as pure functions (docs/ins.md, eq. I19):
// the residual (measured minus predicted) and its Jacobian on the 15 error states, at the nominal
// state x. Error convention of ins_types.hpp: R = R_hat (I + [dtheta x]) (body to NED).
//
//   position of the antenna   z = p + R l                 H = [-R_hat [l x], 0, I, 0, 0]            (I19a)
//   velocity of the antenna   z = v + R (w x l)           H = [-R_hat [(w x l) x], I, 0, R_hat [l x], 0]  (I19b)
//     (w = w_m - b_g the body rate, so a gyro bias error -dbg moves the lever arm's velocity)
//   yaw                       psi = atan2(R10, R00)       H = d psi / d dtheta on the attitude columns  (I19d)
//     (R's first column moves by R_hat (dtheta x e1) = -R_hat [e1 x] dtheta, and
//      d psi = (R00 dR10 - R10 dR00) / (R00^2 + R10^2): defined wherever cos(pitch) != 0)

#include <cmath>

#include "heliest/ins/ins_nominal.hpp"
#include "heliest/ins/ins_types.hpp"
#include "heliest/math/euler.hpp"
#include "heliest/math/skew.hpp"

namespace heliest {
namespace ins {

template <typename Scalar, int M>
struct Linearised {
  Eigen::Matrix<Scalar, M, 1> residual;
  Jacobian<Scalar, M> H = Jacobian<Scalar, M>::Zero();
};

/// Eq. I19a. lever: antenna in body axes from the IMU, m.
template <typename Scalar>
Linearised<Scalar, 3> gps_position_model(const NominalState<Scalar>& x, const Vector3<Scalar>& lever,
                                         const Vector3<Scalar>& z) {
  const Matrix3<Scalar> R = x.q.body_to_nav();
  Linearised<Scalar, 3> m;
  m.residual = z - (x.p + R * lever);
  m.H.template block<3, 3>(0, kAtt) = -R * cross_matrix(lever);
  m.H.template block<3, 3>(0, kPos).setIdentity();
  return m;
}

/// Eq. I19b. rate: the bias-corrected body rate, rad/s.
template <typename Scalar>
Linearised<Scalar, 3> gps_velocity_model(const NominalState<Scalar>& x, const Vector3<Scalar>& lever,
                                         const Vector3<Scalar>& rate, const Vector3<Scalar>& z) {
  const Matrix3<Scalar> R = x.q.body_to_nav();
  const Vector3<Scalar> wl = rate.cross(lever);
  Linearised<Scalar, 3> m;
  m.residual = z - (x.v + R * wl);
  m.H.template block<3, 3>(0, kAtt) = -R * cross_matrix(wl);
  m.H.template block<3, 3>(0, kVel).setIdentity();
  m.H.template block<3, 3>(0, kGyroBias) = R * cross_matrix(lever);
  return m;
}

/// Eq. I19d: the residual wrapped into [-pi, pi).
template <typename Scalar>
Linearised<Scalar, 1> yaw_model(const NominalState<Scalar>& x, Scalar yaw) {
  const Matrix3<Scalar> R = x.q.body_to_nav();
  const Matrix3<Scalar> D = -R * cross_matrix(Vector3<Scalar>::UnitX());
  const Scalar c = R(0, 0), s = R(1, 0);
  Linearised<Scalar, 1> m;
  m.residual(0) = wrap_pi(yaw - std::atan2(s, c));
  m.H.template block<1, 3>(0, kAtt) = (c * D.row(1) - s * D.row(0)) / (c * c + s * s);
  return m;
}

}  // namespace ins
}  // namespace heliest

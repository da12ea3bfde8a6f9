#pragma once
// The coupled filter's discrete process noise Q_d = int_0^dt Phi(dt, s) G Q_c G^T Phi(dt, s)^T ds
// (docs/ins.md, eq. I14).
//
// Four white noises drive the error state (ins_transition.hpp's dynamics): the gyros' rate noise
// n_g (sigma_r^2, the paper's), the gyro bias's random walk n_wg (sigma_w^2, the paper's), the
// accelerometers' noise n_a (sigma_q^2, the paper's velocity random walk) and the accelerometer
// bias's random walk n_wa (sigma_ab^2). With B = R0 [f x] and u the time from the noise to the step's end:
//   attitude and gyro bias   the paper's eq. 19 in closed form (attitude/process_noise.hpp), exact
//   n_a    (rotation invariant: R n_a has covariance sigma_q^2 I whatever R)
//          Q_vv = sigma_q^2 dt,  Q_pv = sigma_q^2 dt^2/2,  Q_pp = sigma_q^2 dt^3/3
//   n_wa   Q_aa = sigma_ab^2 dt,  Q_va = -sigma_ab^2 R0 dt^2/2,  Q_pa = -sigma_ab^2 R0 dt^3/6,
//          Q_vv += sigma_ab^2 dt^3/3,  Q_pv += sigma_ab^2 dt^4/8,  Q_pp += sigma_ab^2 dt^5/20
//   n_g    (an attitude error -n ds becomes a velocity error B u n ds)
//          Q_vt = -sigma_r^2 B dt^2/2,  Q_pt = -sigma_r^2 B dt^3/6,
//          Q_vv += sigma_r^2 B B^T dt^3/3,  Q_pv += sigma_r^2 B B^T dt^4/8,  Q_pp += sigma_r^2 B B^T dt^5/20
//   n_wg   (a bias step n becomes -u n of attitude, B u^2/2 n of velocity, B u^3/6 n of position)
//          Q_vg = sigma_w^2 B dt^3/6,  Q_pg = sigma_w^2 B dt^4/24,  Q_vt += -sigma_w^2 B dt^4/8,
//          Q_pt += -sigma_w^2 B dt^5/30,  Q_vv += sigma_w^2 B B^T dt^5/20,  Q_pv += sigma_w^2 B B^T dt^6/72,
//          Q_pp += sigma_w^2 B B^T dt^7/252
// The terms below the attitude block hold R at R0 over the step and leave out Coriolis and the gravity
// gradient: each is exact to a relative O(|w| dt) (and O(|W| dt), O(|G| dt^2)).

#include "heliest/ins/ins_transition.hpp"
#include "heliest/ins/ins_types.hpp"
#include "heliest/math/skew.hpp"

namespace heliest {
namespace ins {

/// Noise densities of the IMU (continuous-time, per axis).
template <typename Scalar>
struct ImuNoise {
  Scalar sigma_r = Scalar(0);   ///< gyro rate noise, rad/s/sqrt(Hz)
  Scalar sigma_w = Scalar(0);   ///< gyro bias random walk, rad/s^2/sqrt(Hz)
  Scalar sigma_q = Scalar(0);   ///< accelerometer noise (velocity random walk), m/s^2/sqrt(Hz)
  Scalar sigma_ab = Scalar(0);  ///< accelerometer bias random walk, m/s^3/sqrt(Hz)
};

/// Q_d's blocks that are not zero (eq. I14): for the attitude, velocity and position, those on and
/// below the diagonal (row, column); for the biases, the navigation states' rows. The others are
/// their transposes; the bias's own blocks are multiples of I.
template <typename Scalar>
struct InsProcessNoise {
  using Mat3 = Matrix3<Scalar>;
  Mat3 tt, tg;              ///< the paper's eq. 19 (Q11, Q12)
  Mat3 vt, vv, vg, va;      ///< velocity row
  Mat3 pt, pv, pp, pg, pa;  ///< position row
  Scalar gg = Scalar(0);    ///< Q_gg = gg I (sigma_w^2 dt)
  Scalar aa = Scalar(0);    ///< Q_aa = aa I (sigma_ab^2 dt)

  /// Q_d as a dense, symmetric matrix (tests, late updates' prior, the dense benchmark).
  Matrix15<Scalar> dense() const {
    Matrix15<Scalar> Q = Matrix15<Scalar>::Zero();
    Q.template block<3, 3>(kAtt, kAtt) = tt;
    Q.template block<3, 3>(kVel, kVel) = vv;
    Q.template block<3, 3>(kPos, kPos) = pp;
    Q.template block<3, 3>(kGyroBias, kGyroBias) = Mat3::Identity() * gg;
    Q.template block<3, 3>(kAccelBias, kAccelBias) = Mat3::Identity() * aa;
    const auto put = [&Q](int r, int c, const Mat3& m) {
      Q.template block<3, 3>(r, c) = m;
      Q.template block<3, 3>(c, r) = m.transpose();
    };
    put(kAtt, kGyroBias, tg);
    put(kVel, kAtt, vt);
    put(kPos, kAtt, pt);
    put(kPos, kVel, pv);
    put(kVel, kGyroBias, vg);
    put(kPos, kGyroBias, pg);
    put(kVel, kAccelBias, va);
    put(kPos, kAccelBias, pa);
    return Q;
  }
};

/// Eq. I14, by blocks, with the step's rotation series r (of s.w over s.dt).
template <typename Scalar>
InsProcessNoise<Scalar> ins_process_noise_blocks(const StepLinearisation<Scalar>& s, const ImuNoise<Scalar>& n,
                                                 const RotationSeries<Scalar>& r) {
  using Mat3 = Matrix3<Scalar>;
  const Scalar dt = s.dt, dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  const Scalar r2 = n.sigma_r * n.sigma_r, w2 = n.sigma_w * n.sigma_w;
  const Scalar q2 = n.sigma_q * n.sigma_q, a2 = n.sigma_ab * n.sigma_ab;
  const Mat3 I = Mat3::Identity();
  const Mat3 B = s.R0 * cross_matrix(s.f);
  const Mat3 BBt = B * B.transpose();

  InsProcessNoise<Scalar> Q;
  // The paper's eq. 19 (attitude/process_noise.hpp): Q11 = sigma_r^2 dt I + sigma_w^2 (I dt^3/3 +
  // A^2 dt^5 f5), Q12 = -sigma_w^2 Psi2.
  Q.tt = I * (r2 * dt + w2 * dt3 / Scalar(3)) + r.A2 * (w2 * dt5 * r.f5);
  Q.tg = r.Psi2() * -w2;
  Q.gg = w2 * dt;
  Q.aa = a2 * dt;
  Q.vv = I * (q2 * dt + a2 * dt3 / Scalar(3)) + BBt * (r2 * dt3 / Scalar(3) + w2 * dt5 / Scalar(20));
  Q.pv = I * (q2 * dt2 / Scalar(2) + a2 * dt4 / Scalar(8)) + BBt * (r2 * dt4 / Scalar(8) + w2 * dt5 * dt / Scalar(72));
  Q.pp = I * (q2 * dt3 / Scalar(3) + a2 * dt5 / Scalar(20)) + BBt * (r2 * dt5 / Scalar(20) + w2 * dt5 * dt2 / Scalar(252));
  Q.vt = -B * (r2 * dt2 / Scalar(2) + w2 * dt4 / Scalar(8));
  Q.pt = -B * (r2 * dt3 / Scalar(6) + w2 * dt5 / Scalar(30));
  Q.vg = B * (w2 * dt3 / Scalar(6));
  Q.pg = B * (w2 * dt4 / Scalar(24));
  Q.va = -s.R0 * (a2 * dt2 / Scalar(2));
  Q.pa = -s.R0 * (a2 * dt3 / Scalar(6));
  return Q;
}

/// Eq. I14, by blocks.
template <typename Scalar>
InsProcessNoise<Scalar> ins_process_noise_blocks(const StepLinearisation<Scalar>& s, const ImuNoise<Scalar>& n) {
  return ins_process_noise_blocks(s, n, RotationSeries<Scalar>(s.w, s.dt));
}

/// Eq. I14 as a dense matrix.
template <typename Scalar>
Matrix15<Scalar> ins_process_noise(const StepLinearisation<Scalar>& s, const ImuNoise<Scalar>& n) {
  return ins_process_noise_blocks(s, n).dense();
}

}  // namespace ins
}  // namespace heliest

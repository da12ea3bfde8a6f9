#pragma once
// The coupled filter's alignment in flight, from GPS velocity and a heading source (docs/ins.md,
// "Alignment in flight", eqs. I22-I23; the TRIAD of eq. I20 in ins_alignment.hpp).
//
// Between two GPS velocity fixes at t1 < t2 (T = t2 - t1) the velocity changes by the specific force
// turned into the navigation frame, gravity and Coriolis:
//   v2 - v1 = int C_nb(t) f(t) dt + g_n T - 2 [W x] v_mean T.
// Take a gyro frame G: the body axes at some start, turned since by the gyro increments less the
// bias and the Earth's rate (q_g: C(q_g) takes G to the body). G is then fixed in the navigation
// frame, C_nb = C_nG C_Gb with C_nG constant, and
//   int C_nb f dt = C_nG (U(t2) - U(t1)),   U(t) = int C_Gb f dt, accumulated step by step:
//   r1 = v2 - v1 - g_n T + 2 [W x] v_mean T   (navigation frame),   b1 = U(t2) - U(t1)   (frame G)   (I22)
// fix C_nG up to a rotation about r1, whatever the vehicle's acceleration: that is the tilt. The
// rotation about r1 comes from a heading source (the attitude filter, its heading from a compass or
// magnetometer): the azimuth psi of its body x axis, its Euler yaw, which errors of its roll and
// pitch do not move (roll turns x about itself, pitch within the vertical plane through it). The second pair is the body's x
// axis, in G b2 = C(q_g)^T e_x, and in the navigation frame the direction of azimuth psi whose angle
// to r1 is b2's to b1 (so the two pairs agree exactly):
//   r2 = (cos e cos psi, cos e sin psi, -sin e),   P cos e + Q sin e = cos(b1, b2),
//   P = r1^.h, Q = -r1^.z (h the horizontal of azimuth psi, z down): e = phi +- acos(cos(b1, b2) / |(P, Q)|),
//   phi = atan2(Q, P), the root nearer the heading source's own elevation of x (its pitch).
// TRIAD (I20) gives C(q_Gn) = C_Gn and the attitude now is q = q_g (x) q_Gn. The azimuth is undefined
// with x within min_angle of the vertical: degenerate_vector.
//
// Its covariance, in navigation axes (delta-phi = C^T delta-theta): about the two axes perpendicular
// to r1, the first pair's error: per axis the two fixes' velocity variances, the accelerometers'
// velocity random walk over T and the gyro bias's error turning G over half the window, over |r1|^2;
// about r1, the heading source's variance through the azimuth's rate under a turn about r1:
//   P_n = s_t^2 (I - e e^T) + s_h^2 / k^2 e e^T,   e = r1 / |r1|,   k = (e_z - x_z (x.e)) / (1 - x_z^2),
//   s_t^2 = (var_v1 + var_v2 + sigma_q^2 T) / |r1|^2 + var_b T^2 / 4                           (I23)
// with x the body's x axis in navigation axes (z down): k = 1 for a vertical r1 and a level x.
// The window is the caller's: the accumulator runs on every step; U at a fix's time comes from the
// step history (the fix is late), at the steps' own rate (step_rate()).

#include <cmath>

#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/ins/ins_alignment.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {
namespace ins {

/// Eq. I22's accumulator: the gyro frame q_g and the specific force's integral U in it.
template <typename Scalar>
class GyroFrameIntegral {
 public:
  using Vec3 = Vector3<Scalar>;
  using Quat = Quaternion<Scalar>;

  /// G = the body axes now; U = 0.
  void reset() {
    q_g_ = Quat();
    U_.setZero();
    rate_.setZero();
  }
  /// One step of bias-corrected increments (rad, m/s) over dt: the force taken in the step's mean
  /// axes (the rotation of half the step), then the frame turned by the whole.
  void propagate(const Vec3& dtheta, const Vec3& dv, Scalar dt) {
    const Quat half = Quat::from_rotation_vector(Vec3(dtheta / Scalar(2))) * q_g_;
    const Vec3 dU = half.body_to_nav() * dv;
    U_ += dU;
    rate_ = dt > Scalar(0) ? Vec3(dU / dt) : Vec3::Zero();
    q_g_ = (Quat::from_rotation_vector(dtheta) * q_g_).normalized().canonical();
  }
  /// q_g: C(q_g) takes G's axes to the body's (q_g's body_to_nav() takes body vectors to G).
  const Quat& frame() const { return q_g_; }
  /// U = int C_Gb f dt since reset(), m/s.
  const Vec3& integral() const { return U_; }
  /// dU/dt over the last step (U at a time inside it, back from its end).
  const Vec3& step_rate() const { return rate_; }

 private:
  Quat q_g_;
  Vec3 U_ = Vec3::Zero(), rate_ = Vec3::Zero();
};

/// What one GPS velocity fix contributes to eq. I22.
template <typename Scalar>
struct VelocityFix {
  Vector3<Scalar> v = Vector3<Scalar>::Zero();  ///< NED velocity, m/s
  Vector3<Scalar> U = Vector3<Scalar>::Zero();  ///< the accumulator's integral at the fix's time
  Scalar var_v = Scalar(0);                     ///< per-axis variance of v, (m/s)^2
  Scalar t = Scalar(0);                         ///< s, on any clock common to the two fixes
};

/// The rest of eq. I22-I23's inputs.
template <typename Scalar>
struct FlightAlignmentInputs {
  Vector3<Scalar> gravity = Vector3<Scalar>::Zero();     ///< g_n, NED (down positive), m/s^2
  Vector3<Scalar> earth_rate = Vector3<Scalar>::Zero();  ///< W, NED, rad/s (0: no Coriolis)
  Quaternion<Scalar> heading_source;  ///< the attitude with the heading to keep (the attitude filter's), now
  Scalar var_heading = Scalar(0);     ///< its heading's variance, rad^2
  Scalar sigma_q = Scalar(0);         ///< accelerometers' velocity random walk, m/s/sqrt(s)
  Scalar var_bias = Scalar(0);        ///< per-axis variance of the gyro bias the frame was turned with, (rad/s)^2
  Scalar min_angle = Scalar(0.1);     ///< rad: r1 and the x axis nearer parallel than this: degenerate
};

template <typename Scalar>
struct FlightAlignment {
  Status status = Status::not_initialised;
  Quaternion<Scalar> q;                                   ///< the attitude now (navigation to body)
  Quaternion<Scalar> q_Gn;                                ///< navigation to G (C_nG = q_Gn.body_to_nav())
  Matrix3<Scalar> P = Matrix3<Scalar>::Zero();            ///< its covariance, delta-theta (body axes)
  Matrix3<Scalar> P_nav = Matrix3<Scalar>::Zero();        ///< the same in navigation axes (eq. I23)
  Vector3<Scalar> r1 = Vector3<Scalar>::Zero();           ///< eq. I22's navigation-frame vector
};

/// Eqs. I22-I23 from two fixes and the accumulator now (its frame q_g now). Status ok; bad_dt when
/// the fixes are not in order; non_finite_input; degenerate_vector (ins_alignment.hpp's triad).
template <typename Scalar>
FlightAlignment<Scalar> align_in_flight(const VelocityFix<Scalar>& f1, const VelocityFix<Scalar>& f2,
                                        const Quaternion<Scalar>& q_g, const FlightAlignmentInputs<Scalar>& in) {
  using Vec3 = Vector3<Scalar>;
  using Mat3 = Matrix3<Scalar>;
  FlightAlignment<Scalar> a;
  const Scalar T = f2.t - f1.t;
  if (!std::isfinite(T) || !(T > Scalar(0))) return a.status = Status::bad_dt, a;
  if (!is_finite(f1.v) || !is_finite(f2.v) || !is_finite(f1.U) || !is_finite(f2.U) || !is_finite(q_g.coeffs()) ||
      !is_finite(in.heading_source.coeffs()) || !is_finite(in.gravity) || !is_finite(in.earth_rate))
    return a.status = Status::non_finite_input, a;
  const Vec3 v_mean = (f1.v + f2.v) / Scalar(2);
  a.r1 = f2.v - f1.v - in.gravity * T + Scalar(2) * in.earth_rate.cross(v_mean) * T;  // I22
  const Vec3 b1 = f2.U - f1.U;
  const Vec3 b2 = q_g.body_to_nav() * Vec3::UnitX();
  const Vec3 x_src = in.heading_source.body_to_nav() * Vec3::UnitX();
  const Scalar horizontal = std::hypot(x_src.x(), x_src.y());
  const Scalar n1 = a.r1.norm(), nb1 = b1.norm();
  if (!(horizontal > std::sin(in.min_angle)) || !(n1 > Scalar(0)) || !(nb1 > Scalar(0)))
    return a.status = Status::degenerate_vector, a;
  const Vec3 h(x_src.x() / horizontal, x_src.y() / horizontal, Scalar(0)), r1n = a.r1 / n1;
  const Scalar cp = r1n.dot(h), cq = -r1n.z();  // eq. I22's P and Q
  const Scalar c = std::fmax(Scalar(-1), std::fmin(Scalar(1), b1.dot(b2) / (nb1 * std::hypot(cp, cq))));
  const Scalar phi = std::atan2(cq, cp), spread = std::acos(c), elev_src = std::atan2(-x_src.z(), horizontal);
  const Scalar elev_plus = phi + spread, elev_minus = phi - spread;
  const Scalar elev = std::fabs(elev_plus - elev_src) < std::fabs(elev_minus - elev_src) ? elev_plus : elev_minus;
  const Vec3 r2 = h * std::cos(elev) - Vec3::UnitZ() * std::sin(elev);
  a.status = triad(a.r1, r2, b1, b2, in.min_angle, a.q_Gn);  // C(q_Gn): navigation to G
  if (a.status != Status::ok) return a;
  a.q = (q_g * a.q_Gn).normalized().canonical();
  const Scalar n2 = a.r1.squaredNorm();
  const Scalar var_tilt = (f1.var_v + f2.var_v + in.sigma_q * in.sigma_q * T) / n2 + in.var_bias * T * T / Scalar(4);
  const Vec3 e = a.r1 / std::sqrt(n2);
  const Mat3 E = e * e.transpose();
  // A turn d(alpha) about e moves x by d(alpha) e x x, its azimuth by d(psi) = d(alpha) (e_z - x_z (x.e))
  // / (1 - x_z^2) (z down): the heading's variance about e is var_heading / (d(psi)/d(alpha))^2.
  const Vec3 x = a.q.body_to_nav() * Vec3::UnitX();
  const Scalar dpsi_dalpha = (e.z() - x.z() * x.dot(e)) / (Scalar(1) - x.z() * x.z());
  a.P_nav = (Mat3::Identity() - E) * var_tilt + E * (in.var_heading / (dpsi_dalpha * dpsi_dalpha));  // I23
  const Mat3 C = a.q.rotation_matrix();
  const Mat3 P = C * a.P_nav * C.transpose();
  a.P = (P + P.transpose()) / Scalar(2);
  return a;
}

/// Another attitude q_other (covariance P_other, delta-theta in its body axes) against eq. I22's tilt:
/// their difference about the two axes perpendicular to r1 (the rotation about r1 is the heading
/// source's, not tested), with the sum of the two covariances there, inside chi-square's 99.9 % for
/// 2 dof (-2 ln 0.001 = 13.8). False for an alignment that is not ok.
template <typename Scalar>
bool tilts_agree(const FlightAlignment<Scalar>& a, const Quaternion<Scalar>& q_other, const Matrix3<Scalar>& P_other) {
  using Vec3 = Vector3<Scalar>;
  if (a.status != Status::ok) return false;
  const Matrix3<Scalar> R = q_other.body_to_nav();
  const Vec3 e = a.r1.normalized();
  const Vec3 b1 = e.unitOrthogonal(), b2 = e.cross(b1);
  const Vec3 dphi = R * a.q.small_angle_from(q_other);  // navigation axes
  const Matrix3<Scalar> S = R * P_other * R.transpose() + a.P_nav;
  const Scalar z1 = b1.dot(dphi), z2 = b2.dot(dphi);
  const Scalar s11 = b1.dot(S * b1), s12 = b1.dot(S * b2), s22 = b2.dot(S * b2), det = s11 * s22 - s12 * s12;
  const Scalar chi2_999_2dof = Scalar(13.815510557964274);
  return det > Scalar(0) && (s22 * z1 * z1 - Scalar(2) * s12 * z1 * z2 + s11 * z2 * z2) <= chi2_999_2dof * det;
}

}  // namespace ins
}  // namespace heliest

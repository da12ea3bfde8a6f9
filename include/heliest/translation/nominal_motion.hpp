#pragma once
// heliest::NominalMotion: the nominal translational integration of eqs. 3-5 alone (no covariance,
// no gain): position and velocity from the specific force rotated to NED plus gravity. This is all
// dead reckoning needs, and the nominal state TranslationFilter corrects.

#include "heliest/math/types.hpp"

namespace heliest {

template <typename Scalar>
struct NominalMotion {
  using Vec3 = Vector3<Scalar>;
  using Mat3 = Matrix3<Scalar>;

  Vec3 r = Vec3::Zero();  ///< m, NED
  Vec3 u = Vec3::Zero();  ///< m/s, NED
  Vec3 gravity = Vec3::Zero();  ///< m/s^2, NED (0, 0, g)

  void start(const Vec3& r0, const Vec3& u0) {
    r = r0;
    u = u0;
    have_prev_ = false;
  }

  /// Specific force f_b (m/s^2) at the end of the interval, C_bn at that instant: trapezoidal in
  /// acceleration (exact for acceleration linear in time).
  void propagate(const Vec3& specific_force_body, const Mat3& C_body_to_nav, Scalar dt) {
    const Vec3 a_now = C_body_to_nav * specific_force_body + gravity;
    const Vec3 a_prev = have_prev_ ? a_prev_ : a_now;
    r += u * dt + (Scalar(2) * a_prev + a_now) * (dt * dt / Scalar(6));
    u += (a_prev + a_now) * (dt / Scalar(2));
    remember(a_now, C_body_to_nav);
  }

  /// Delta-velocity increment (m/s) over dt, rotated with the mean of the start and end rotations.
  void propagate_increment(const Vec3& delta_velocity_body, const Mat3& C_body_to_nav, Scalar dt) {
    const Mat3 C_mean = have_prev_ ? Mat3((C_prev_ + C_body_to_nav) / Scalar(2)) : C_body_to_nav;
    const Vec3 dv_nav = C_mean * delta_velocity_body + gravity * dt;
    r += u * dt + dv_nav * (dt / Scalar(2));
    u += dv_nav;
    remember(dv_nav / dt, C_body_to_nav);
  }

  /// NED acceleration a_n of the last propagation (mean over the interval for an increment), m/s^2.
  const Vec3& acceleration() const { return a_prev_; }

 private:
  void remember(const Vec3& a, const Mat3& C) {
    a_prev_ = a;
    C_prev_ = C;
    have_prev_ = true;
  }

  Vec3 a_prev_ = Vec3::Zero();
  Mat3 C_prev_ = Mat3::Identity();
  bool have_prev_ = false;
};

}  // namespace heliest

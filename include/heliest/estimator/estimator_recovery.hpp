#pragma once
// heliest::Estimator, the attitude's recovery from a large error and its heading's late alignment
// (included by estimator.hpp, which declares the class; docs/estimator.md, "Recovery and tilt
// without a heading"). The geometry is in realignment.hpp, the timing in recovery_monitor.hpp.
//
// - Tilt without a heading source: try_align() starts the attitude from the tilt alone after
//   heading_wait_us; the heading's variance is that of an unknown angle (start_covariance), nothing
//   but the gyros moves it, and flag_heading_unobserved is set until a heading sample aligns it
//   (align_heading: a rotation about the vertical, which leaves the tilt exactly as it was).
// - Recovery: each accelerometer and magnetometer update reports whether the sample agreed with the
//   estimate and whether it was consistent in itself (gravity_consistent, field_consistent). When a
//   reference's consistent samples have disagreed for recovery_after_us it has outvoted the estimate:
//   the tilt is re-levelled to the accelerometer (realign_tilt: the heading becomes unobserved, and
//   the next magnetometer sample aligns it), or the heading alone is re-aligned to the field.

#include <cmath>

#include "heliest/estimator/estimator.hpp"

namespace heliest {

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Matrix6<Scalar> Estimator<Scalar, I, A, H>::start_covariance(const Quat& q, bool heading) const {
  const auto& c = config_.attitude;
  Matrix6<Scalar> P = initial_diagonal(c.initial_sigma_attitude, c.initial_sigma_bias).asDiagonal();
  if (!heading)
    P.template topLeftCorner<3, 3>() = aligned_covariance(q, c.initial_sigma_attitude, unobserved_heading_sigma<Scalar>());
  return P;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Scalar Estimator<Scalar, I, A, H>::heading_variance() const {
  const Vec3 z = attitude_.quaternion().rotation_matrix().col(2);  // the navigation vertical, body axes
  return z.dot(attitude_.covariance().template topLeftCorner<3, 3>() * z);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::align_heading(Scalar dpsi, Scalar sigma) {
  const Quat q = rotate_heading(attitude_.quaternion(), dpsi);
  const Matrix6<Scalar> P = reset_heading_covariance(attitude_.covariance(), q, sigma);
  if (attitude_.initialise(q, attitude_.bias(), P) != Status::ok) return;
  history_.correct_attitudes(heading_rotation(dpsi));
  heading_aligned_ = true;
  heading_timer_.reset();
  forget_tilt_windows();  // their navigation axes have turned
  health_[index(Sensor::compass)].restore();
  monitor_.reset();
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::forget_tilt_windows() {
  tilt_average_.reset();
  tilt_votes_ = {};
  have_prev_tilt_ = have_prev_lowpass_ = false;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::forget_gyro_frame() {
#ifndef HELIEST_NO_TILT_LOWPASS
  tilt_lowpass_.reset();
#endif
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::restart_tilt_windows() {
  forget_tilt_windows();
  forget_gyro_frame();  // (a heading alignment keeps it: the gyros' frame has not turned)
  tilt_timer_.reset(), heading_timer_.reset();
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::realign_tilt(TimeUs t, const Vec3& f, Scalar sigma) {
  const Quat q_at = attitude_record(t);
  Quat levelled;
  if (level_to_gravity(q_at, f, levelled) != Status::ok) return;
  const Quat corr = q_at.conjugate() * levelled;  // navigation-frame correction: q (x) corr
  const Quat q = (attitude_.quaternion() * corr).normalized().canonical();
  Matrix6<Scalar> P = Matrix6<Scalar>::Zero();
  P.template topLeftCorner<3, 3>() = aligned_covariance(q, sigma, unobserved_heading_sigma<Scalar>());
  P.template bottomRightCorner<3, 3>() = attitude_.covariance().template bottomRightCorner<3, 3>();
  if (attitude_.initialise(q, attitude_.bias(), P) != Status::ok) return;
  history_.correct_attitudes(corr);
  heading_aligned_ = false;  // the next heading sample aligns it
  restart_tilt_windows();
  health_[index(Sensor::inclinometer)].restore();
  monitor_.reset();
  ++estimate_.attitude_realignments;
  latch(flag_attitude_realigned);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::outvoted(DisagreementTimer& timer, Sensor k, TimeUs t, bool consistent) {
  const Status last = status(k).last;
  if (last != Status::ok && last != Status::isolated && last != Status::rejected_by_gate) return false;
  timer.observe(t, last != Status::rejected_by_gate, consistent, config_.recovery_after_us);
  return timer.due(config_.recovery_after_us, config_.recovery_min_samples);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::gravity_consistent(TimeUs, const Vec3& f) const {
  // The norm alone: the translational filter's acceleration cannot tell, as it is the accelerometer
  // rotated by the very attitude in question. A steady turn or a climb's acceleration of a (m/s^2)
  // adds about a^2 / (2 g) to the norm: inside the tolerance only below about 0.3 g for 2 s.
  const Scalar tol = config_.recovery_gravity_tolerance;
  if (!(std::fabs(f.norm() - Scalar(g0)) <= tol)) return false;
  // With a magnetometer in use, the two references must agree about the field's dip.
  if (have_field_ref_ && have_m_)
    return std::fabs(dip_between(f, last_m_) - field_dip_) <= config_.recovery_dip_tolerance;
  return true;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::field_consistent(const Vec3& m) const {
  if (!have_field_ref_ || !have_f_) return false;
  if (!(std::fabs(m.norm() / field_strength_ - Scalar(1)) <= config_.recovery_field_tolerance)) return false;
  if (!(std::fabs(last_f_.norm() - Scalar(g0)) <= config_.recovery_gravity_tolerance)) return false;
  return std::fabs(dip_between(last_f_, m) - field_dip_) <= config_.recovery_dip_tolerance;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::learn_field(const Vec3& m) {
  if (have_field_ref_) return true;
  const Vec3& ref = config_.magnetic_reference_ned;
  if (ref.norm() > Scalar(0)) {  // configured (the World Magnetic Model at the place): its direction and strength
    field_ref_ = ref, field_strength_ = ref.norm();
    field_dip_ = std::atan2(ref.z(), std::hypot(ref.x(), ref.y()));
    return have_field_ref_ = true;
  }
  // Learned: the strength, and the dip against the accelerometer's vertical (attitude-free, so a
  // wrong attitude estimate cannot teach a wrong dip); the declination from the configuration.
  if (!have_f_ || !(std::fabs(last_f_.norm() - Scalar(g0)) <= config_.recovery_gravity_tolerance)) return false;
  const Scalar dip = dip_between(last_f_, m);
  if (!std::isfinite(dip)) return false;
  field_strength_ = m.norm(), field_dip_ = dip;
  const Scalar d = config_.magnetic_declination;
  field_ref_ = field_strength_ * Vec3(std::cos(dip) * std::cos(d), std::cos(dip) * std::sin(d), std::sin(dip));
  return have_field_ref_ = true;
}

}  // namespace heliest

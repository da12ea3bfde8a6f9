#pragma once
// heliest::Estimator, the coupled mode (included by estimator.hpp, which declares the class;
// docs/estimator.md, "Two modes"). The alignment and the attitude filter up to the first GPS fix
// are the decoupled mode's; that fix starts the coupled filter (ins/ins_filter.hpp) from the
// attitude filter's attitude, bias and covariance, and from then on it takes the base step and
// every aiding sample, each at its own time through the step history (eq. I21), through the same
// order, staleness, stuck and health checks. The tilt sensor is an aid only when configured
// (CoupledSettings::tilt_aid); otherwise its samples are counted unused (Status::not_used).
// Where HELIEST_NO_COUPLED compiles the mode out, these are the decoupled mode's alone.

#include "heliest/estimator/estimator.hpp"

namespace heliest {

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::record_step(TimeUs t, Scalar dt) {
#ifndef HELIEST_NO_COUPLED
  if (coupled_navigating()) {
    const auto& x = ins_.state();
    return history_.record({t, dt, x.q, x.p, x.v, Vec3((x.v - coupled_velocity_before_) / dt), true});
  }
#endif
#ifdef HELIEST_FLIGHT_ALIGNMENT
  // Waiting for the coupled start: no position yet; the record's velocity is the alignment in flight's
  // integral U (eq. I22, its rate over the step beside it), so that a late fix finds U at its time.
  if (config_.filter == FilterMode::coupled && config_.coupled.align_in_flight)
    return history_.record({t, dt, attitude_.quaternion(), Vec3::Zero(), gyro_frame_.integral(), gyro_frame_.step_rate(),
                            false});
#endif
  const bool pos = translation_.initialised();
  const Vec3 zero = Vec3::Zero();
  history_.record({t, dt, attitude_.quaternion(), pos ? translation_.position() : zero,
                   pos ? translation_.velocity() : zero, pos ? translation_.acceleration() : zero, pos});
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::observe_gps_velocity(TimeUs t, const Vec3& u_fix, Scalar var_u) {
  // Over at least a second, and only where it stands out of the velocity's noise (three sigma; at
  // rest GPS velocity noise differenced over 0.2 s would tilt the estimate by degrees).
  if (!have_gps_velocity_) last_gps_velocity_ = u_fix, gps_velocity_us_ = t, have_gps_velocity_ = true;
  const Scalar base = seconds<Scalar>(t - gps_velocity_us_);
  if (base > Scalar(3)) {
    last_gps_velocity_ = u_fix, gps_velocity_us_ = t;  // too old to difference
  } else if (base >= Scalar(1)) {
    const Vec3 a = (u_fix - last_gps_velocity_) / base;
    const Scalar sigma_a = std::sqrt(Scalar(2) * var_u) / base;
    gps_acceleration_ = a.norm() > Scalar(3) * sigma_a ? a : Vec3::Zero();
    gps_acceleration_us_ = t, have_gps_acceleration_ = true;
    last_gps_velocity_ = u_fix, gps_velocity_us_ = t;
  }
}

#ifndef HELIEST_NO_COUPLED

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::coupled_navigating() const {
  return ins_.initialised();
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
auto Estimator<Scalar, I, A, H>::current_attitude() const -> Quat {
  return coupled_navigating() ? ins_.state().q : attitude_.quaternion();
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Status Estimator<Scalar, I, A, H>::propagate_coupled(const Vec3& dtheta, const Vec3& dvel, bool rates, Scalar dt) {
  coupled_velocity_before_ = ins_.state().v;
  const Status st = rates ? ins_.propagate(Vec3(dtheta * dt), Vec3(dvel * dt), dt) : ins_.propagate(dtheta, dvel, dt);
  if (st != Status::ok) return st;
  rates ? dr_.propagate(dtheta, dvel, dt) : dr_.propagate_increment(dtheta, dvel, dt);
  return Status::ok;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Status Estimator<Scalar, I, A, H>::start_coupled(const GpsSample<Scalar>& s, const Vec3& u0,
                                                 const Vector6<Scalar>& d) {
  using State = typename InsFilter<Scalar>::State;
  using Mat15 = ins::Matrix15<Scalar>;
  State x;
  x.q = attitude_.quaternion();
  x.gyro_bias = attitude_.bias();
  // The fix is the antenna's: the IMU is a lever arm from it (its velocity too, turning at the rate).
  const Matrix3<Scalar> R = x.q.body_to_nav();
  const Vec3& l = config_.coupled.lever_arm;
  x.p = s.position - R * l;
  x.v = u0 - R * attitude_.rate().cross(l);
  Mat15 P = Mat15::Zero();
  const Matrix6<Scalar>& Pa = attitude_.covariance();  // delta-theta, delta-b: the same states, axes, sign
  P.template block<3, 3>(ins::kAtt, ins::kAtt) = Pa.template topLeftCorner<3, 3>();
  P.template block<3, 3>(ins::kAtt, ins::kGyroBias) = Pa.template topRightCorner<3, 3>();
  P.template block<3, 3>(ins::kGyroBias, ins::kAtt) = Pa.template bottomLeftCorner<3, 3>();
  P.template block<3, 3>(ins::kGyroBias, ins::kGyroBias) = Pa.template bottomRightCorner<3, 3>();
  P.template block<3, 3>(ins::kPos, ins::kPos) = d.template head<3>().asDiagonal();
  P.template block<3, 3>(ins::kVel, ins::kVel) = d.template tail<3>().asDiagonal();
  const Scalar sa = config_.coupled.initial_sigma_accel_bias;
  P.template block<3, 3>(ins::kAccelBias, ins::kAccelBias) = Matrix3<Scalar>::Identity() * (sa * sa);
  return ins_.initialise(x, P);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
auto Estimator<Scalar, I, A, H>::coupled_epoch(long j, TimeUs t) const -> typename InsFilter<Scalar>::Epoch {
  typename InsFilter<Scalar>::Epoch at{ins_.state(), Scalar(0)};
  at.x.q = history_.back(std::size_t(j)).q;
  at.x.p = history_.position_at(j, t);
  at.x.v = history_.velocity_at(j, t);
  at.tau = history_.time_since(j, t);
  return at;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_gps_coupled(const GpsSample<Scalar>& s, long j) {
  SensorStatus& st = status(Sensor::gps);
  const typename InsFilter<Scalar>::Epoch at = coupled_epoch(j, s.time_us);
  const auto x0 = ins_.state();
  const bool with_velocity = s.velocity_sigma > Scalar(0);
  const Scalar sd = s.sigma_down > Scalar(0) ? s.sigma_down : s.sigma;
  const auto keep = [&](const auto& r) {
    if (r.status == Status::ok || r.status == Status::rejected_by_gate) gps_innovation_ = r.innovation.template head<3>();
  };
  const bool fused = with_velocity ? fuse_with_health(Sensor::gps, ins_, [&](auto& f) {
    const auto r = f.update_gps_fix(at, s.position, s.velocity, s.sigma, sd, s.velocity_sigma);
    return keep(r), r;
  }) : fuse_with_health(Sensor::gps, ins_, [&](auto& f) {
    const auto r = f.update_gps_position(at, s.position, s.sigma, sd);
    return keep(r), r;
  });
  if (!fused) return;
  const auto& x = ins_.state();
  const Vec3 var_v = ins_.covariance().diagonal().template segment<3>(ins::kVel);
  observe_gps_velocity(s.time_us, with_velocity ? s.velocity : x.v,
                       with_velocity ? s.velocity_sigma * s.velocity_sigma : var_v.mean());
  last_gps_fused_us_ = s.time_us;
  // The recorded steps since the fix share its correction (a later late sample is taken against them).
  history_.carry_correction(j, at.tau, Vec3(x.p - x0.p), Vec3(x.v - x0.v));
  history_.correct_attitudes(x0.q.conjugate() * x.q);
  if (j > 0) ++st.late;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
template <typename Update>
void Estimator<Scalar, I, A, H>::fuse_coupled(Sensor k, TimeUs t, const Update& update) {
  SensorStatus& st = status(k);
  if (k == Sensor::inclinometer && !config_.coupled.tilt_aid) return count(st, Status::not_used, st.unused);
  const long j = history_.at_or_after(t);
  // Taken before the coupled filter started (a step recorded without its state): nothing to fuse it into.
  if (j > 0 && !history_.back(std::size_t(j)).has_position) return count(st, Status::stale_sample, st.stale);
  if (j > 0) ++st.late;
  const typename InsFilter<Scalar>::Epoch at = j > 0 ? coupled_epoch(j, t) : ins_.now();
  ins_.at(at);
  const Quat q0 = ins_.state().q;
  const bool fused = fuse_with_health(k, ins_, [&](auto& f) { return update(f, at.x.q); });
  if (!fused) return;
  if (k == Sensor::compass) heading_aligned_ = true;  // a tilt-only start's heading, now observed
  history_.correct_attitudes(q0.conjugate() * ins_.state().q);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::reopen_coupled(bool translation_too) {
  using Mat15 = ins::Matrix15<Scalar>;
  Mat15 P = ins_.covariance();
  const auto reopen = [&P](int i, const Matrix3<Scalar>& block) {
    P.template middleRows<3>(i).setZero();
    P.template middleCols<3>(i).setZero();
    P.template block<3, 3>(i, i) = block;
  };
  reopen(ins::kAtt, start_covariance(ins_.state().q, heading_aligned_).template topLeftCorner<3, 3>());
  if (translation_too) {
    const auto& c = config_.translation;
    const Scalar since_fix = seconds<Scalar>(imu_.last_us() - last_gps_fused_us_);
    const Vector6<Scalar> d = reopened_translation(initial_diagonal(c.initial_sigma_position, c.initial_sigma_velocity),
                                                   gps_innovation_, since_fix);
    reopen(ins::kPos, d.template head<3>().asDiagonal());
    reopen(ins::kVel, d.template tail<3>().asDiagonal());
  }
  ins_.initialise(ins_.state(), P);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::guard_coupled(CovarianceCheck depth) {
  const Integrity i = guard_integrity(static_cast<InsFilter<Scalar>&>(ins_), depth);
  if (i == Integrity::repaired) ++estimate_.covariance_repairs, latch(flag_covariance_repaired);
  if (i == Integrity::lost) reinitialise();
  return i != Integrity::lost;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::publish_coupled() {
  const auto& x = ins_.state();
  const auto d = ins_.covariance().diagonal();
  estimate_.attitude = x.q;
  estimate_.euler = euler_from_quaternion(x.q);
  estimate_.rate = ins_.rate();
  estimate_.gyro_bias = x.gyro_bias;
  estimate_.accel_bias = x.accel_bias;
  estimate_.attitude_variance << d.template segment<3>(ins::kAtt), d.template segment<3>(ins::kGyroBias);
  estimate_.position = x.p;
  estimate_.velocity = x.v;
  estimate_.translation_variance << d.template segment<3>(ins::kPos), d.template segment<3>(ins::kVel);
  estimate_.dr_attitude = dr_.quaternion();
  estimate_.dr_position = dr_.position();
  estimate_.dr_velocity = dr_.velocity();
}

#else  // HELIEST_NO_COUPLED: the decoupled mode alone (validate() refuses the coupled one)

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::coupled_navigating() const {
  return false;
}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
auto Estimator<Scalar, I, A, H>::current_attitude() const -> Quat {
  return attitude_.quaternion();
}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Status Estimator<Scalar, I, A, H>::propagate_coupled(const Vec3&, const Vec3&, bool, Scalar) {
  return Status::not_initialised;
}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Status Estimator<Scalar, I, A, H>::start_coupled(const GpsSample<Scalar>&, const Vec3&, const Vector6<Scalar>&) {
  return Status::bad_noise;
}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_gps_coupled(const GpsSample<Scalar>&, long) {}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
template <typename Update>
void Estimator<Scalar, I, A, H>::fuse_coupled(Sensor, TimeUs, const Update&) {}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::reopen_coupled(bool) {}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::guard_coupled(CovarianceCheck) {
  return true;
}
template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::publish_coupled() {}

#endif

// The alignment in flight (ins_flight_alignment.hpp); where HELIEST_NO_COUPLED or
// HELIEST_NO_FLIGHT_ALIGNMENT compiles it out, the first fix starts the coupled filter.
#ifdef HELIEST_FLIGHT_ALIGNMENT

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::align_in_flight(const GpsSample<Scalar>& s, const Vector6<Scalar>& d) {
  if (config_.filter != FilterMode::coupled || !config_.coupled.align_in_flight || !(s.velocity_sigma > Scalar(0)))
    return false;
  SensorStatus& st = status(Sensor::gps);
  const long j = history_.at_or_after(s.time_us);
  if (j < 0) return count(st, Status::stale_sample, st.stale), true;
  // Eq. I22 at the IMU: the antenna's velocity less the lever arm's turning (the attitude filter's).
  const Matrix3<Scalar> R_att = attitude_.quaternion().body_to_nav();
  const Vec3& l = config_.coupled.lever_arm;
  ins::VelocityFix<Scalar> fix;
  fix.v = s.velocity - R_att * attitude_.rate().cross(l);
  fix.U = history_.velocity_at(j, s.time_us);
  fix.var_v = s.velocity_sigma * s.velocity_sigma;
  const TimeUs span = config_.coupled.alignment_span_us;
  if (!have_first_fix_ || s.time_us - first_fix_us_ > 3 * span || s.time_us <= first_fix_us_) {
    first_fix_ = fix, first_fix_us_ = s.time_us, have_first_fix_ = true;  // the window opens here
    return count(st, Status::ok, st.fused), true;
  }
  if (s.time_us - first_fix_us_ < span) return count(st, Status::ok, st.fused), true;  // still open
  fix.t = seconds<Scalar>(s.time_us - first_fix_us_);
  first_fix_.t = Scalar(0);
  ins::FlightAlignmentInputs<Scalar> in;
  const auto nav = ins_.earth();
  in.gravity = nav.gravity(Vec3(s.position - R_att * l));
  in.earth_rate = nav.earth_rate();
  in.heading_source = attitude_.quaternion();
  in.var_heading = heading_aligned_ ? heading_variance() : unobserved_heading_sigma<Scalar>() * unobserved_heading_sigma<Scalar>();
  in.sigma_q = config_.translation.sigma_q;
  in.var_bias = attitude_.covariance().template bottomRightCorner<3, 3>().trace() / Scalar(3);
  const ins::FlightAlignment<Scalar> a = ins::align_in_flight(first_fix_, fix, gyro_frame_.frame(), in);
  first_fix_ = fix, first_fix_us_ = s.time_us;  // the next window opens here
  if (a.status != Status::ok) return count(st, a.status, st.invalid), true;
  // Within their joint 99.9 % the tilt sensors read gravity, and the attitude filter (the more precise
  // at rest) starts the coupled filter; beyond it, they read the vehicle's acceleration too.
  if (ins::tilts_agree(a, attitude_.quaternion(), Matrix3<Scalar>(attitude_.covariance().template topLeftCorner<3, 3>())))
    return false;
  // The coupled filter from eq. I22's attitude (eq. I23's covariance) and the fix carried from its
  // time to now along the aligned frame: dv = C_nG (U_now - U_fix) + g tau.
  using State = typename InsFilter<Scalar>::State;
  using Mat15 = ins::Matrix15<Scalar>;
  const Scalar tau = history_.time_since(j, s.time_us);
  State x;
  x.q = a.q;
  x.gyro_bias = attitude_.bias();
  const Matrix3<Scalar> R = x.q.body_to_nav();
  const Vec3 p_fix = s.position - R * l;
  x.v = fix.v + a.q_Gn.body_to_nav() * Vec3(gyro_frame_.integral() - fix.U) + in.gravity * tau;
  x.p = p_fix + (fix.v + x.v) * (tau / Scalar(2));
  Mat15 P = Mat15::Zero();
  P.template block<3, 3>(ins::kAtt, ins::kAtt) = a.P;
  P.template block<3, 3>(ins::kGyroBias, ins::kGyroBias) = attitude_.covariance().template bottomRightCorner<3, 3>();
  P.template block<3, 3>(ins::kPos, ins::kPos) = d.template head<3>().asDiagonal();
  const Scalar sq = config_.translation.sigma_q;
  P.template block<3, 3>(ins::kVel, ins::kVel) = Matrix3<Scalar>::Identity() * (fix.var_v + sq * sq * tau);
  const Scalar sa = config_.coupled.initial_sigma_accel_bias;
  P.template block<3, 3>(ins::kAccelBias, ins::kAccelBias) = Matrix3<Scalar>::Identity() * (sa * sa);
  if (const Status ts = ins_.initialise(x, P); ts != Status::ok) return count(st, ts, st.invalid), true;
  carry_.cancel();  // the fix's own velocity, not the one carried over a gap
  ++estimate_.in_flight_alignments;
  now_navigating(s);
  return true;
}

#else

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::align_in_flight(const GpsSample<Scalar>&, const Vector6<Scalar>&) {
  return false;
}

#endif

}  // namespace heliest

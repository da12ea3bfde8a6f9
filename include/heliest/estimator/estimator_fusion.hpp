#pragma once
// heliest::Estimator, the fusion of the aiding samples (included by estimator.hpp, which declares
// the class): order and staleness, alignment samples, the stuck detector, late samples against the
// step history, the gate and the sensors' health, the attitude reset policy (eqs. 14-16).

#include <type_traits>

#include "heliest/estimator/estimator.hpp"

namespace heliest {

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse(Queue k) {
#ifndef HELIEST_NO_VECTOR_SENSORS
  if (k == Queue::accelerometer) {
    take_accelerometer(*inputs_.accelerometer().front());
    inputs_.accelerometer().pop();
  } else if (k == Queue::magnetometer) {
    fuse_magnetometer(*inputs_.magnetometer().front());
    inputs_.magnetometer().pop();
  } else
#else  // a flash-limited build's switch (estimator_config.hpp): the raw vectors counted unused
  if (k == Queue::accelerometer || k == Queue::magnetometer) {
    SensorStatus& st = status(k == Queue::accelerometer ? Sensor::inclinometer : Sensor::compass);
    count(st, Status::not_used, st.unused);
    if (k == Queue::accelerometer) inputs_.accelerometer().pop();
    else inputs_.magnetometer().pop();
  } else
#endif
  if (k == Queue::inclinometer) {
    const InclinometerSample<Scalar>& s = *inputs_.inclinometer().front();
    fuse_attitude_sensor(
        Sensor::inclinometer, s.time_us, Vec3(s.roll, s.pitch, Scalar(0)), [&] { alignment_.inclinometers(s.roll, s.pitch, s.time_us); },
        [&](auto& f, const Quat& q) { return f.update_inclinometers_at(q, s.roll, s.pitch); });
    inputs_.inclinometer().pop();
  } else if (k == Queue::compass) {
    const CompassSample<Scalar>& s = *inputs_.compass().front();
    fuse_attitude_sensor(Sensor::compass, s.time_us, Vec3(s.yaw, Scalar(0), Scalar(0)), [&] { alignment_.compass(s.yaw); },
                         [&](auto& f, const Quat& q) { return f.update_compass_at(q, s.yaw); });
    inputs_.compass().pop();
  } else {
    fuse_gps(*inputs_.gps().front());
    inputs_.gps().pop();
  }
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::admissible(Sensor k, TimeUs t, bool finite) {
  SensorStatus& st = status(k);
  if (!time_in_range(t)) return count(st, Status::bad_time, st.invalid), false;
  if (have_last_[index(k)] && t <= st.last_time_us) return count(st, Status::out_of_order, st.out_of_order), false;
  if (mode_ != EstimatorMode::waiting_for_attitude && imu_.last_us() - t > config_.max_latency_us)
    return count(st, Status::stale_sample, st.stale), false;
  if (!finite) return count(st, Status::non_finite_input, st.invalid), false;
  return true;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
bool Estimator<Scalar, I, A, H>::stuck(Sensor k, const Vec3& value) {
  const bool stuck = health_[index(k)].stuck(value == last_value_[index(k)]);
  if (stuck) count(status(k), Status::stuck, status(k).stuck);
  else last_value_[index(k)] = value;
  return stuck;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
template <typename Align, typename Update>
void Estimator<Scalar, I, A, H>::fuse_attitude_sensor(Sensor k, TimeUs t, const Vec3& value, const Align& align,
                                                      const Update& update) {
  if (admissible(k, t, is_finite(value))) apply_attitude_sensor(k, t, value, align, update);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
template <typename Align, typename Update>
void Estimator<Scalar, I, A, H>::apply_attitude_sensor(Sensor k, TimeUs t, const Vec3& value, const Align& align,
                                                       const Update& update) {
  mark_used(k, t);
  if (mode_ == EstimatorMode::waiting_for_attitude) return align(), try_align(k, t);
  if (stuck(k, value)) return;
  if (coupled_navigating()) return fuse_coupled(k, t, update);
  const Quat q_at = attitude_at(t, status(k));
  // A compass arriving after a tilt-only alignment aligns the heading (the magnetometer's own
  // path does the same before it comes here).
  if (k == Sensor::compass && !heading_aligned_)
    return count(status(k), Status::ok, status(k).fused),
           align_heading(wrap_pi(value.x() - euler_from_quaternion(q_at).psi), config_.attitude.sigma_compass);
  fuse_with_health(k, attitude_, [&](auto& f) { return update(f, q_at); });
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_gps(const GpsSample<Scalar>& s) {
  SensorStatus& st = status(Sensor::gps);
  const bool finite = is_finite(s.position) && is_finite(s.sigma) && is_finite(s.sigma_down) &&
                      is_finite(s.velocity) && is_finite(s.velocity_sigma);
  if (!admissible(Sensor::gps, s.time_us, finite)) return;
  // An accuracy is positive (0: unknown, the configured one; no velocity): a negative one is bad input.
  if (s.sigma < Scalar(0) || s.sigma_down < Scalar(0) || s.velocity_sigma < Scalar(0))
    return count(st, Status::bad_noise, st.invalid);
  if (mode_ == EstimatorMode::waiting_for_attitude) return count(st, Status::not_initialised, st.unused);
  mark_used(Sensor::gps, s.time_us);
  if (mode_ == EstimatorMode::waiting_for_position) return start_translation(s);
  const long j = history_.at_or_after(s.time_us);
  if (j < 0 || !history_.back(std::size_t(j)).has_position) return count(st, Status::stale_sample, st.stale);
  if (stuck(Sensor::gps, s.position)) return;
  if (coupled_navigating()) return fuse_gps_coupled(s, j);
  // Late fixes are exact (the error dynamics are linear): TranslationFilter::update_gps_delayed.
  const Scalar tau = history_.time_since(j, s.time_us);
  const Vec3 r_fix = history_.position_at(j, s.time_us), r0 = translation_.position(), u0 = translation_.velocity();
  // With velocity (and a full covariance): one 6-row update at the fix's time; in fixed-gain mode the
  // velocity is not used (the steady-state gain is the position-only one) and is counted.
  const bool with_velocity = s.velocity_sigma > Scalar(0) && !config_.translation.fixed_gain;
  if (s.velocity_sigma > Scalar(0) && config_.translation.fixed_gain) translation_.count_velocity_ignored();
  const auto keep = [&](const auto& r) {
    if (r.status == Status::ok || r.status == Status::rejected_by_gate) gps_innovation_ = r.innovation.template head<3>();
  };
  const bool fused = with_velocity ? fuse_with_health(Sensor::gps, translation_, [&](auto& f) {
    const auto r = f.update_gps_fix_delayed(s.position, r_fix, s.velocity, history_.velocity_at(j, s.time_us), tau,
                                            s.sigma, s.sigma_down, s.velocity_sigma);
    return keep(r), r;
  }) : fuse_with_health(Sensor::gps, translation_, [&](auto& f) {
    const auto r = f.update_gps_delayed(s.position, r_fix, tau, s.sigma, s.sigma_down);
    return keep(r), r;
  });
  if (!fused) return;
  // The acceleration the accelerometer's gravity update takes as the vehicle's own: the aided
  // velocity's change (estimator_coupled.hpp).
  observe_gps_velocity(s.time_us, with_velocity ? s.velocity : translation_.velocity(),
                       with_velocity ? s.velocity_sigma * s.velocity_sigma
                                     : translation_.covariance().diagonal().template tail<3>().mean());
  last_gps_fused_us_ = s.time_us;
  history_.carry_correction(j, tau, translation_.position() - r0, translation_.velocity() - u0);
  if (j > 0) ++st.late;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
template <typename Filter, typename Update>
bool Estimator<Scalar, I, A, H>::fuse_with_health(Sensor k, Filter& filter, const Update& update) {
  const bool isolated = health_[index(k)].failed();
  const bool unobserved = k != Sensor::gps && !heading_aligned_;
  const Matrix3<Scalar> R_before = attitude_.quaternion().body_to_nav();
  const auto r = isolated ? [&] { Filter probe = filter; return update(probe); }() : update(filter);
  // With the heading unobserved, a tilt correction turns the body axes under a heading variance of an
  // unknown angle: kept in the old body axes, that variance would leak into the tilt and every later
  // tilt sample would shrink it. Re-expressed in the new body axes (the navigation-frame covariance
  // the update computed, unchanged by the injection), it stays about the vertical.
  if (std::is_same<Filter, AttitudeFilter<Scalar>>::value && unobserved && !isolated && r.status == Status::ok) {
    Matrix6<Scalar> G = Matrix6<Scalar>::Identity();
    G.template topLeftCorner<3, 3>() = attitude_.quaternion().rotation_matrix() * R_before;  // R_new^T R_old
    attitude_.set_covariance(G * attitude_.covariance() * G.transpose());
  }
  count_update(status(k), r, isolated);
  if (health_[index(k)].judge(r.status) == SensorHealthMachine::Event::failed) suspect_attitude();
  const bool fused = !isolated && r.status == Status::ok;
  const Scalar nis_per_dof = Scalar(r.nis) / Scalar(r.innovation.size());
  if (fused && k != Sensor::gps && monitor_.observe(k == Sensor::compass, nis_per_dof)) reopen_attitude();
  return fused;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::suspect_attitude() {
  const Suspect what = suspect(health_[1].failed(), health_[2].failed(), health_[3].failed());
  if (coupled_navigating() && what != Suspect::none) {
    reopen_coupled(what == Suspect::attitude_and_translation), monitor_.reset();
    ++estimate_.attitude_resets, latch(flag_attitude_reset);
    if (what == Suspect::attitude_and_translation) ++estimate_.translation_resets;
    return;
  }
  if (what != Suspect::none) reopen_attitude();
  if (what != Suspect::attitude_and_translation || !translation_.initialised()) return;
  const auto& c = config_.translation;
  const Scalar since_fix = seconds<Scalar>(imu_.last_us() - last_gps_fused_us_);
  const Vector6<Scalar> d =
      reopened_translation(initial_diagonal(c.initial_sigma_position, c.initial_sigma_velocity), gps_innovation_, since_fix);
  translation_.initialise(translation_.position(), translation_.velocity(), Matrix6<Scalar>(d.asDiagonal()));
  ++estimate_.translation_resets;
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::reopen_attitude() {
  // Re-opened to the start's covariance; a heading nothing has aligned stays unobserved.
  if (coupled_navigating()) {
    reopen_coupled(false), monitor_.reset();
    return (void)++estimate_.attitude_resets, latch(flag_attitude_reset);
  }
  const Quat q = attitude_.quaternion();
  Matrix6<Scalar> P = start_covariance(q, heading_aligned_);
  attitude_.initialise(q, attitude_.bias(), P);
  monitor_.reset();
  ++estimate_.attitude_resets;
  latch(flag_attitude_reset);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
auto Estimator<Scalar, I, A, H>::attitude_at(TimeUs t, SensorStatus& st) -> Quat {
  if (history_.at_or_after(t) > 0) ++st.late;
  return attitude_record(t);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
auto Estimator<Scalar, I, A, H>::attitude_record(TimeUs t) const -> Quat {
  const long j = history_.at_or_after(t);
  return j <= 0 ? current_attitude() : history_.back(std::size_t(j)).q;
}

}  // namespace heliest

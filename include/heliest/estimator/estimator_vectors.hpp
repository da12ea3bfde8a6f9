#pragma once
// heliest::Estimator, the raw vector sensors (included by estimator.hpp, which declares the class).
//
// Accelerometer: the tilt sensor, in the inclinometers' place (their slot, health machine, gate and
// update, with EstimatorConfig::sigma_accelerometer_tilt). Each sample is checked (time, order,
// NaN, zero, an axis at or beyond accelerometer_range_per_axis: counted invalid), then averaged over
// attitude_sensor_period_us (vector_average.hpp; in navigation axes once aligned); each completed
// window's mean is a gravity-direction update at the window's mean time, against the attitude of
// that time. With tilt_from_imu the IMU samples' own specific force feeds the same average instead.
//
// Magnetometer: the heading sensor, in the compass's place: the field turned into navigation axes
// with the filter's whole attitude at the sample's time (the step history; while aligning, the tilt
// the alignment has), its heading against the reference's. Both sensors' sigmas follow their
// disturbance, held (disturbance_hold.hpp). Rest detection (detect_rest) turns still stretches into
// zero-rate updates of the gyro bias. All of it runs in step(), on the loop's thread. The reference
// field (strength and dip) is learned from the first sample unless configured; it tells a
// consistent field from a disturbed one (estimator_recovery.hpp).

#include "heliest/attitude/adaptive_noise.hpp"
#include "heliest/attitude/vector_sensors.hpp"
#include "heliest/estimator/estimator.hpp"

namespace heliest {

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
Scalar Estimator<Scalar, I, A, H>::known(Scalar x) {
  return x == x ? x : Scalar(0);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::detect_rest(const ImuSample<Scalar>& s, Scalar dt) {
  const Vec3 rate = s.rates ? s.delta_theta : Vec3(s.delta_theta / dt);
  const Vec3 f = s.rates ? s.delta_velocity : Vec3(s.delta_velocity / dt);
  if (!rest_.observe(rate, f, dt)) {
    rest_sum_.setZero(), rest_span_ = Scalar(0);
    return;
  }
  // Disjoint windows of rest.min_duration, each one update: the mean rate of a window is b + the
  // mean of the rate noise (sigma_r^2 / T) + whatever rotation the thresholds let through
  // (attitude.sigma_zero_rate covers both).
  rest_sum_ += rate * dt, rest_span_ += dt;
  if (rest_span_ < config_.rest.min_duration) return;
  attitude_.update_zero_rate(Vec3(rest_sum_ / rest_span_), Scalar(0));
  rest_sum_.setZero(), rest_span_ = Scalar(0);
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::take_accelerometer(const AccelerometerSample<Scalar>& s) {
  SensorStatus& st = status(Sensor::inclinometer);
  if (config_.tilt_from_imu) return count(st, Status::not_initialised, st.unused);  // the IMU is the tilt sensor
  if (!time_in_range(s.time_us)) return count(st, Status::bad_time, st.invalid);
  if (have_accelerometer_ && s.time_us <= last_accelerometer_us_) return count(st, Status::out_of_order, st.out_of_order);
  const Vec3& f = s.specific_force;
  if (!is_finite(f)) return count(st, Status::non_finite_input, st.invalid);
  if (!(f.cwiseAbs().maxCoeff() < config_.accelerometer_range_per_axis))
    return count(st, Status::specific_force_out_of_range, st.invalid);
  if (!(f.cwiseAbs().maxCoeff() > Scalar(0))) return count(st, Status::degenerate_vector, st.invalid);
  have_accelerometer_ = true, last_accelerometer_us_ = s.time_us;
  ++st.averaged;
  // Once aligned, in navigation axes with the attitude of the sample's time.
  const Vec3 v = mode_ == EstimatorMode::waiting_for_attitude
                     ? f
                     : Vec3(attitude_record(s.time_us).body_to_nav() * f);
  if (tilt_average_.add(s.time_us, s.time_us, v, Scalar(1), config_.attitude_sensor_period_us))
    fuse_tilt(tilt_average_.done());
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::take_imu_tilt(const ImuSample<Scalar>& s, Scalar dt, const Matrix3<Scalar>& C_bn) {
  // Increments: the mean specific force over (t - dt, t], valid at the interval's middle; rates: at t.
  const TimeUs t = s.rates ? s.time_us : s.time_us - TimeUs(std::lround(dt * Scalar(5e5)));
  const Vec3 weighted = C_bn * (s.rates ? Vec3(s.delta_velocity * dt) : s.delta_velocity);
  if (!tilt_average_.add(s.time_us, t, weighted, dt, config_.attitude_sensor_period_us)) return;
  inputs_.note_derived(Sensor::inclinometer);
  ++status(Sensor::inclinometer).averaged;  // fuse_tilt moves the window's one count to its outcome
  fuse_tilt(tilt_average_.done());
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_tilt(const typename VectorAverage<Scalar>::Window& w) {
  SensorStatus& st = status(Sensor::inclinometer);
  --st.averaged;  // the window's last sample: its outcome is counted below
  if (!admissible(Sensor::inclinometer, w.time_us, is_finite(w.mean))) return;
  // Aligned, the window was averaged in navigation axes (through the gyro-propagated attitude of
  // each sample, so a fast rotation does not smear it): its mean is seen in the body axes of the
  // window's time, q_at. The attitude error over a window is common to its samples: the update's
  // Jacobian is the one of a single sample at that time.
  const bool nav = mode_ != EstimatorMode::waiting_for_attitude;
  // The vehicle's own acceleration, from the GPS-aided velocity's change between fixes (not the
  // translational filter's nominal acceleration: that is this accelerometer rotated by the attitude
  // under test, and would predict the measurement whatever the attitude).
  const bool recent = have_gps_acceleration_ && w.time_us - gps_acceleration_us_ <= TimeUs(3000000);
  const Vec3 a_nav = recent ? gps_acceleration_ : Vec3::Zero();
  const Vec3 f_pred = a_nav - Vec3(Scalar(0), Scalar(0), Scalar(g0));
  const Quat q_at = nav ? attitude_record(w.time_us) : Quat();
  const Scalar sigma0 = config_.sigma_accelerometer_tilt > Scalar(0) ? config_.sigma_accelerometer_tilt
                                                                      : config_.attitude.sigma_gravity;
  // Weighted by the acceleration the filter does not know of: the norm's departure from the
  // prediction, and the change from the previous window's mean (both in navigation axes, so
  // turning does not count; / sqrt(2), the error of one mean if the two are independent: a tap, a
  // translation, vibration the window does not average out).
  const auto disturbance = [&](const Vec3& mean_nav, const Vec3& f, Vec3& prev, bool& have_prev) {
    const Scalar change = nav && have_prev ? (mean_nav - prev).norm() / std::sqrt(Scalar(2)) : Scalar(0);
    if (nav) prev = mean_nav, have_prev = true;
    return std::hypot(known(gravity_disturbance(f, f_pred, config_.accelerometer_disturbance_gain)), change / f.norm());
  };
  Vec3 mean = w.mean, f = nav ? Vec3(q_at.rotation_matrix() * mean) : mean;
  if (!(f.norm() >= config_.attitude.min_specific_force)) return count(st, Status::degenerate_vector, st.invalid);
  // What stands out of sigma0 is held and charged to the next windows as a shared error
  // (disturbance_hold.hpp).
  const Scalar own = disturbance(mean, f, prev_tilt_mean_, have_prev_tilt_);
  accel_hold_.observe(w.time_us, disturbance_beyond(own, sigma0), config_.disturbance_hold_us);
  Scalar sigma = std::hypot(sigma0, std::max(own, accel_hold_.inflated(config_.disturbance_hold_us)));
  // The low-passed window instead where it is the better measurement: its disturbance, that of the
  // accelerations the low-pass let through, and the gyros' frame's drift over its lag.
  // The vehicle's acceleration when known (a_nav) is taken out before and put back after.
#ifndef HELIEST_NO_TILT_LOWPASS
  if (nav && config_.tilt_lowpass_us > 0 && !coupled_navigating()) {
    const Quat q = attitude_.quaternion();
    const Vec3 mean_lp = tilt_lowpass_.filter(Vec3(w.mean - a_nav), q, w.time_us, config_.tilt_lowpass_us) + a_nav;
    const Vec3 f_lp = q_at.rotation_matrix() * mean_lp;
    if (f_lp.norm() >= config_.attitude.min_specific_force) {
      const auto& ac = config_.attitude;
      const Scalar drift = tilt_lowpass_.lag_sigma(ac.sigma_gyro_scale, ac.sigma_r,
                                                   attitude_.covariance().template bottomRightCorner<3, 3>().trace() / Scalar(3));
      const Scalar sigma_lp =
          std::hypot(std::hypot(sigma0, disturbance(mean_lp, f_lp, prev_lowpass_mean_, have_prev_lowpass_)), drift);
      if (sigma_lp < sigma) mean = mean_lp, f = f_lp, sigma = sigma_lp;
    }
  }
#endif
  last_f_ = f, last_f_us_ = w.time_us, have_f_ = true;
  apply_attitude_sensor(
      Sensor::inclinometer, w.time_us, f, [&] { alignment_.gravity(f, w.time_us); },
      [&](auto& filter, const Quat& q) { return filter.update_gravity_at(q, f, a_nav, sigma); });
  if (!nav || mode_ == EstimatorMode::waiting_for_attitude || coupled_navigating()) return;
  // Recovery: the tilt is re-levelled to the mean of the consistent windows that disagreed, and only
  // when that mean itself disagrees (a burst of vibration scatters the windows, not their mean).
  if (!tilt_timer_.running()) tilt_votes_ = {};
  const bool consistent = gravity_consistent(w.time_us, f);
  const bool due = outvoted(tilt_timer_, Sensor::inclinometer, w.time_us, consistent);
  if (consistent && st.last == Status::rejected_by_gate) tilt_votes_.sum_nav += mean, ++tilt_votes_.count;
  if (!due || tilt_votes_.count == 0) return;
  const Vec3 mean_nav = tilt_votes_.sum_nav / Scalar(tilt_votes_.count);
  const Scalar off = std::atan2(mean_nav.cross(f_pred).norm(), mean_nav.dot(f_pred));
  if (off > std::sqrt(config_.attitude.gate_gravity) * sigma0)
    return realign_tilt(w.time_us, Vec3(q_at.rotation_matrix() * mean_nav), sigma0);
  tilt_timer_.reset(), tilt_votes_ = {};  // the windows were disturbed, the estimate is right
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_magnetometer(const MagnetometerSample<Scalar>& s) {
  SensorStatus& st = status(Sensor::compass);
  if (!admissible(Sensor::compass, s.time_us, is_finite(s.field))) return;
  if (!(s.field.cwiseAbs().maxCoeff() > Scalar(0))) return count(st, Status::degenerate_vector, st.invalid);
  const Scalar sigma0 = config_.sigma_magnetometer_heading > Scalar(0) ? config_.sigma_magnetometer_heading
                                                                        : config_.attitude.sigma_field;
  const bool aligning = mode_ == EstimatorMode::waiting_for_attitude;
  if (aligning && !alignment_.has_tilt()) return count(st, Status::not_initialised, st.unused);  // no tilt yet
  if (!learn_field(s.field)) return count(st, Status::not_initialised, st.unused);  // no vertical to learn the dip against
  // The attitude the field is seen with: the alignment's tilt, or the filter's at the sample's time.
  const Quat q_at = aligning ? alignment_.tilt_attitude() : attitude_record(s.time_us);
  Scalar dpsi = Scalar(0);
  if (const Status cs = heading_offset(q_at, s.field, field_ref_, dpsi); cs != Status::ok)
    return count(st, cs, st.invalid);
  last_m_ = s.field, have_m_ = true;
  // The heading's sigma (one magnetometer sample's heading after tilt compensation), inflated by the
  // field's departure from the reference in strength and dip (a magnet, a motor current).
  const Scalar own = known(field_disturbance(s.field, q_at, field_ref_, config_.field_strength_gain, config_.field_dip_gain));
  field_hold_.observe(s.time_us, disturbance_beyond(own, sigma0), config_.disturbance_hold_us);
  const Scalar sigma = std::hypot(sigma0, std::max(own, field_hold_.inflated(config_.disturbance_hold_us)));
  if (!aligning && !heading_aligned_ && !coupled_navigating()) {  // tilt-only start or a tilt re-alignment: this aligns the heading
    mark_used(Sensor::compass, s.time_us);
    if (stuck(Sensor::compass, s.field)) return;
    if (history_.at_or_after(s.time_us) > 0) ++st.late;
    count(st, Status::ok, st.fused);
    return align_heading(dpsi, sigma0);
  }
  // Heading only: a disturbed field cannot tilt the estimate (AttitudeFilter::update_field_at takes
  // the whole direction, for a user whose field is clean).
  apply_attitude_sensor(Sensor::compass, s.time_us, s.field, [&] { alignment_.heading(dpsi); },
                        [&](auto& f, const Quat& q) { return f.update_field_heading_at(q, s.field, field_ref_, sigma); });
  if (!aligning && !coupled_navigating() && outvoted(heading_timer_, Sensor::compass, s.time_us, field_consistent(s.field)) &&
      !tilt_timer_.running())
    align_heading(dpsi, sigma0), ++estimate_.attitude_realignments, latch(flag_attitude_realigned);
}

}  // namespace heliest

#pragma once
// heliest::Estimator: the paper's two filters composed into a fixed-rate loop (sections 4-5).
// Attitude first: gyro increments propagate the indirect attitude filter, inclinometers and compass
// update it. The translational error-state filter integrates the accelerometers rotated by that
// attitude, and GPS fixes update it. Dead reckoning runs beside them.
//
// This file only orders the parts (docs/estimator.md, "The parts"): input_queues.hpp, imu_check.hpp,
// step_history.hpp, sensor_health.hpp, fault_policy.hpp, divergence_monitor.hpp, alignment.hpp,
// integrity_guard.hpp, accounting.hpp.
//
// The clock: step(now) is called by the loop's timer with the present on the time tags' clock (the
// sensor unit's). Every timeout, the IMU's included, is judged against now; fusion and staleness
// against the IMU's time (a sample is fused once the IMU has reached it). A host that does not run
// on the sensors' clock maps its own onto it: now = the latest time tag received + the host time
// elapsed since it was received. With no clock at all, the latest time tag seen is the best there
// is, and a silent IMU then goes unreported.
//
// No heap after construction, no exceptions, no locks or blocking in step() or push().

#include <cstddef>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/estimator/accounting.hpp"
#include "heliest/estimator/alignment.hpp"
#include "heliest/estimator/dead_reckoning.hpp"
#include "heliest/estimator/divergence_monitor.hpp"
#include "heliest/estimator/estimate.hpp"
#include "heliest/estimator/estimator_config.hpp"
#include "heliest/estimator/fault_policy.hpp"
#include "heliest/estimator/imu_check.hpp"
#include "heliest/estimator/input_queues.hpp"
#include "heliest/estimator/integrity_guard.hpp"
#include "heliest/estimator/sensor_health.hpp"
#include "heliest/estimator/step_history.hpp"
#include "heliest/translation/translation_filter.hpp"

namespace heliest {

template <typename Scalar, std::size_t ImuCapacity = 16, std::size_t AidingCapacity = 4, std::size_t HistoryLength = 32>
class Estimator {
 public:
  using Config = EstimatorConfig<Scalar>;
  using Quat = Quaternion<Scalar>;
  using Vec3 = Vector3<Scalar>;

  explicit Estimator(const Config& config = Config())
      : config_(config), attitude_(config.attitude), translation_(config.translation), dr_(config.translation),
        health_{SensorHealthMachine(), SensorHealthMachine(config.inclinometer_health),
                SensorHealthMachine(config.compass_health), SensorHealthMachine(config.gps_health)},
        monitor_(config.attitude_nis_limit, config.attitude_nis_window) {
    config_status_ = validate(config);
    if (config_status_ == Status::ok) config_status_ = attitude_.config_status();
    if (config_status_ == Status::ok) config_status_ = translation_.config_status();
  }

  /// Status::ok, or why the config is unusable (then initialise() refuses and nothing aligns).
  Status config_status() const { return config_status_; }

  /// Producer side (one producer per sensor, any thread): false when the sensor's ring is full.
  template <typename Sample>
  bool push(const Sample& s) { return inputs_.push(s); }

  /// The loop (section 4): every queued IMU sample is one base step, then every aiding sample the
  /// IMU has reached is fused in time order; the estimate is published with timeouts against now.
  const Estimate<Scalar>& step(TimeUs now) {
    if (!time_in_range(now)) now = imu_.last_us();
    ImuSample<Scalar> s;
    while (inputs_.imu().pop(s)) process_imu(s);
    // Aligning, every queued sample is due (they are what aligns the attitude).
    const auto next = [&] { return inputs_.next_due(imu_.last_us(), mode_ == EstimatorMode::waiting_for_attitude); };
    for (Sensor k = next(); k != Sensor::none; k = next()) fuse(k);
    if (config_.check_integrity) check_integrity();
    publish(now);
    return estimate_;
  }

  /// Skips the alignment: starts both filters and dead reckoning at a known state.
  Status initialise(const Quat& q0, const Vec3& r0, const Vec3& u0 = Vec3::Zero()) {
    if (config_status_ != Status::ok) return config_status_;
    if (const Status st = attitude_.initialise(q0); st != Status::ok) return st;
    if (const Status st = translation_.initialise(r0, u0); st != Status::ok) return st;
    dr_.initialise(q0, r0, u0);
    history_.clear();
    mode_ = EstimatorMode::navigating;
    return Status::ok;
  }

  const Estimate<Scalar>& estimate() const { return estimate_; }
  const AttitudeFilter<Scalar>& attitude_filter() const { return attitude_; }
  const TranslationFilter<Scalar>& translation_filter() const { return translation_; }
  const DeadReckoning<Scalar>& dead_reckoning() const { return dr_; }
  const Config& config() const { return config_; }
  EstimatorMode mode() const { return mode_; }

 private:
  // ---- the base step: one IMU sample propagates both filters and dead reckoning (eqs. 3-5, 10-13)

  void process_imu(const ImuSample<Scalar>& s) {
    SensorStatus& st = status(Sensor::imu);
    const auto v = imu_.admit(s, config_.imu_period_us, config_.gyro_range_per_axis,
                              config_.accelerometer_range_per_axis, config_.max_imu_gap_us);
    if (v.status == Status::out_of_order) return count(st, v.status, st.out_of_order);
    if (v.status == Status::rate_out_of_range || v.status == Status::specific_force_out_of_range)
      return latch(flag_imu_saturated), count(st, v.status, st.saturated);  // lost: bridged by the next
    if (v.status != Status::ok) return count(st, v.status, st.invalid);
    if (v.interval == ImuInterval::too_long) reinitialise(), latch(flag_imu_gap);
    if (mode_ == EstimatorMode::waiting_for_attitude) {
      imu_.accept(s, v.dt);
      return count(st, Status::not_initialised, st.unused);
    }
    if (v.interval == ImuInterval::lost_frames) {  // hold the last sample over the lost frames
      const ImuSample<Scalar> b = imu_.bridge(v.missing);
      propagate(b.delta_theta, b.delta_velocity, b.rates, v.missing);
      ++estimate_.imu_gaps;
    }
    if (const Status ps = propagate(s.delta_theta, s.delta_velocity, s.rates, v.dt); ps != Status::ok)
      return count(st, ps, st.invalid);
    imu_.accept(s, v.dt);
    const bool pos = translation_.initialised();
    const Vec3 zero = Vec3::Zero();
    history_.record({s.time_us, v.dt, attitude_.quaternion(), pos ? translation_.position() : zero,
                     pos ? translation_.velocity() : zero, pos ? translation_.acceleration() : zero, pos});
    ++estimate_.steps;
    st.last_time_us = s.time_us;
    count(st, Status::ok, st.fused);
  }

  /// The attitude decides whether the step is taken; a translational step the filter refuses
  /// (absurd specific force) is counted there and flagged.
  Status propagate(const Vec3& dtheta, const Vec3& dvel, bool rates, Scalar dt) {
    const Status st = rates ? attitude_.propagate(dtheta, dt) : attitude_.propagate_increment(dtheta, dt);
    if (st != Status::ok) return st;
    const Matrix3<Scalar> C = attitude_.quaternion().body_to_nav();
    if (translation_.initialised() &&
        (rates ? translation_.propagate(dvel, C, dt) : translation_.propagate_increment(dvel, C, dt)) != Status::ok)
      latch(flag_bad_input);
    rates ? dr_.propagate(dtheta, dvel, dt) : dr_.propagate_increment(dtheta, dvel, dt);
    return Status::ok;
  }

  // ---- aiding samples (eqs. 14-16): order and staleness, alignment, stuck, gate, health

  void fuse(Sensor k) {
    if (k == Sensor::inclinometer) {
      const InclinometerSample<Scalar>& s = *inputs_.inclinometer().front();
      fuse_attitude_sensor(
          k, s.time_us, Vec3(s.roll, s.pitch, Scalar(0)), [&] { alignment_.inclinometers(s.roll, s.pitch); },
          [&](auto& f, const Quat& q) { return f.update_inclinometers_at(q, s.roll, s.pitch); });
      inputs_.inclinometer().pop();
    } else if (k == Sensor::compass) {
      const CompassSample<Scalar>& s = *inputs_.compass().front();
      fuse_attitude_sensor(k, s.time_us, Vec3(s.yaw, Scalar(0), Scalar(0)), [&] { alignment_.compass(s.yaw); },
                           [&](auto& f, const Quat& q) { return f.update_compass_at(q, s.yaw); });
      inputs_.compass().pop();
    } else {
      fuse_gps(*inputs_.gps().front());
      inputs_.gps().pop();
    }
  }

  /// Order, staleness (against the IMU's time) and finiteness; true when the sample may be used.
  bool admissible(Sensor k, TimeUs t, bool finite) {
    SensorStatus& st = status(k);
    if (!time_in_range(t)) return count(st, Status::bad_time, st.invalid), false;
    if (have_last_[index(k)] && t <= st.last_time_us) return count(st, Status::out_of_order, st.out_of_order), false;
    if (mode_ != EstimatorMode::waiting_for_attitude && imu_.last_us() - t > config_.max_latency_us)
      return count(st, Status::stale_sample, st.stale), false;
    if (!finite) return count(st, Status::non_finite_input, st.invalid), false;
    return true;
  }

  /// Marks the sample used (for order and timeouts).
  void mark_used(Sensor k, TimeUs t) { have_last_[index(k)] = true, status(k).last_time_us = t; }

  /// The stuck detector; true when the sample is stuck (counted, dropped).
  bool stuck(Sensor k, const Vec3& value) {
    const bool stuck = health_[index(k)].stuck(value == last_value_[index(k)]);
    if (stuck) count(status(k), Status::stuck, status(k).stuck);
    else last_value_[index(k)] = value;
    return stuck;
  }

  /// Inclinometers or compass: align with the sample, or update against the attitude at its time.
  template <typename Align, typename Update>
  void fuse_attitude_sensor(Sensor k, TimeUs t, const Vec3& value, const Align& align, const Update& update) {
    if (!admissible(k, t, is_finite(value))) return;
    mark_used(k, t);
    if (mode_ == EstimatorMode::waiting_for_attitude) return align(), try_align(k);
    if (stuck(k, value)) return;
    const Quat q_at = attitude_at(t, status(k));
    fuse_with_health(k, attitude_, [&](auto& f) { return update(f, q_at); });
  }

  void fuse_gps(const GpsSample<Scalar>& s) {
    SensorStatus& st = status(Sensor::gps);
    if (!admissible(Sensor::gps, s.time_us, is_finite(s.position) && is_finite(s.sigma))) return;
    if (mode_ == EstimatorMode::waiting_for_attitude) return count(st, Status::not_initialised, st.unused);
    mark_used(Sensor::gps, s.time_us);
    if (mode_ == EstimatorMode::waiting_for_position) return start_translation(s);
    const long j = history_.at_or_after(s.time_us);
    if (j < 0 || !history_.back(std::size_t(j)).has_position) return count(st, Status::stale_sample, st.stale);
    if (stuck(Sensor::gps, s.position)) return;
    // Late fixes are exact (the error dynamics are linear): TranslationFilter::update_gps_delayed.
    const Scalar tau = history_.time_since(j, s.time_us);
    const Vec3 r_fix = history_.position_at(j, s.time_us), r0 = translation_.position(), u0 = translation_.velocity();
    const bool fused = fuse_with_health(Sensor::gps, translation_, [&](auto& f) {
      const auto r = f.update_gps_delayed(s.position, r_fix, tau, s.sigma);
      if (r.status == Status::ok || r.status == Status::rejected_by_gate) gps_innovation_ = r.innovation;
      return r;
    });
    if (!fused) return;
    last_gps_fused_us_ = s.time_us;
    history_.carry_correction(j, tau, translation_.position() - r0, translation_.velocity() - u0);
    if (j > 0) ++st.late;
  }

  /// Runs update on the live filter, or, while the sensor is failed, on a copy (tested against the
  /// gate, state untouched: Status::isolated), then lets the health machine judge. True when fused.
  template <typename Filter, typename Update>
  bool fuse_with_health(Sensor k, Filter& filter, const Update& update) {
    const bool isolated = health_[index(k)].failed();
    const auto r = isolated ? [&] { Filter probe = filter; return update(probe); }() : update(filter);
    count_update(status(k), r, isolated);
    if (health_[index(k)].judge(r.status) == SensorHealthMachine::Event::failed) suspect_attitude();
    const bool fused = !isolated && r.status == Status::ok;
    const Scalar nis_per_dof = Scalar(r.nis) / Scalar(r.innovation.size());
    if (fused && k != Sensor::gps && monitor_.observe(k == Sensor::compass, nis_per_dof)) reopen_attitude();
    return fused;
  }

  /// Sensors failing together implicate the attitude (fault_policy.hpp).
  void suspect_attitude() {
    const Suspect what = suspect(health_[1].failed(), health_[2].failed(), health_[3].failed());
    if (what != Suspect::none) reopen_attitude();
    if (what != Suspect::attitude_and_translation || !translation_.initialised()) return;
    const auto& c = config_.translation;
    const Scalar since_fix = seconds<Scalar>(imu_.last_us() - last_gps_fused_us_);
    const Vector6<Scalar> d =
        reopened_translation(initial_diagonal(c.initial_sigma_position, c.initial_sigma_velocity), gps_innovation_, since_fix);
    translation_.initialise(translation_.position(), translation_.velocity(), Matrix6<Scalar>(d.asDiagonal()));
    ++estimate_.translation_resets;
  }

  void reopen_attitude() {
    attitude_.initialise(attitude_.quaternion(), attitude_.bias());
    monitor_.reset();
    ++estimate_.attitude_resets;
    latch(flag_attitude_reset);
  }

  /// The attitude at time t: the current one within the current step, else the recorded one.
  Quat attitude_at(TimeUs t, SensorStatus& st) {
    const long j = history_.at_or_after(t);
    if (j <= 0) return attitude_.quaternion();
    ++st.late;
    return history_.back(std::size_t(j)).q;
  }

  // ---- alignment, re-initialisation, integrity

  void try_align(Sensor k) {
    count(status(k), Status::ok, status(k).fused);
    if (!alignment_.ready() || attitude_.initialise(alignment_.attitude()) != Status::ok) return;
    dr_.initialise_attitude(alignment_.attitude());
    mode_ = EstimatorMode::waiting_for_position;
  }

  void start_translation(const GpsSample<Scalar>& s) {
    SensorStatus& st = status(Sensor::gps);
    const auto& c = config_.translation;
    Vector6<Scalar> d = initial_diagonal(c.initial_sigma_position, c.initial_sigma_velocity);
    const Vec3 u0 = carry_.release(s.time_us, d);
    if (const Status ts = translation_.initialise(s.position, u0, Matrix6<Scalar>(d.asDiagonal())); ts != Status::ok)
      return count(st, ts, st.invalid);
    dr_.initialise_position(s.position);  // the unaided baseline restarts at rest
    mode_ = EstimatorMode::navigating;
    count(st, Status::ok, st.fused);
  }

  /// After an IMU gap too long to bridge: align again; in flight, carry the velocity (alignment.hpp).
  void reinitialise() {
    Vec3 a = Vec3::Zero();
    Scalar span = Scalar(0);
    const bool mean = history_.mean_acceleration(a, span);
    const Scalar q = config_.translation.sigma_q;
    if (translation_.initialised()) carry_.capture(imu_.last_us(), translation_.velocity(), mean, a, span, q);
    else carry_.cancel();
    attitude_.reset(), translation_.reset(), dr_.reset(), alignment_.reset(), history_.clear();
    mode_ = EstimatorMode::waiting_for_attitude;
    ++estimate_.reinitialisations;
  }

  void check_integrity() {
    const auto guard = [&](auto& filter) {
      const Integrity i = guard_integrity(filter);
      if (i == Integrity::repaired) ++estimate_.covariance_repairs, latch(flag_covariance_repaired);
      if (i == Integrity::lost) reinitialise();
      return i != Integrity::lost;
    };
    if (guard(attitude_)) guard(translation_);
  }

  // ---- accounting and the published estimate

  SensorStatus& status(Sensor k) { return sensors_[index(k)]; }
  void latch(std::uint32_t flag) { estimate_.flags_latched |= flag; }

  void publish(TimeUs now) {
    estimate_.time_us = imu_.last_us(), estimate_.now_us = now, estimate_.mode = mode_;
    publish_state(estimate_, attitude_, translation_, dr_);
    const TimeUs periods[] = {config_.imu_period_us, config_.attitude_sensor_period_us,
                              config_.attitude_sensor_period_us, config_.gps_period_us};
    estimate_.flags_now = 0;
    for (std::size_t i = 0; i < sensor_count; ++i) {
      SensorStatus& st = sensors_[i];
      st.received = inputs_.received(Sensor(i)), st.dropped = inputs_.dropped(Sensor(i));
      const bool have = i == 0 ? imu_.have() : have_last_[i];
      publish_sensor(i, st, health_[i], have, i == 0 ? imu_.last_us() : st.last_time_us, now,
                     TimeUs(config_.timeout_periods) * periods[i], estimate_.flags_now, estimate_.flags_latched);
    }
    estimate_.imu = sensors_[0], estimate_.inclinometer = sensors_[1], estimate_.compass = sensors_[2];
    estimate_.gps = sensors_[3];
  }

  Config config_;
  Status config_status_ = Status::ok;
  AttitudeFilter<Scalar> attitude_;
  TranslationFilter<Scalar> translation_;
  DeadReckoning<Scalar> dr_;
  InputQueues<Scalar, ImuCapacity, AidingCapacity> inputs_;
  StepHistory<Scalar, HistoryLength> history_;
  SensorHealthMachine health_[sensor_count];
  DivergenceMonitor<Scalar> monitor_;
  Alignment<Scalar> alignment_;
  VelocityCarry<Scalar> carry_;
  SensorStatus sensors_[sensor_count];
  bool have_last_[sensor_count] = {};
  Vec3 last_value_[sensor_count] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // the stuck detector's
  ImuInput<Scalar> imu_;
  TimeUs last_gps_fused_us_ = 0;
  EstimatorMode mode_ = EstimatorMode::waiting_for_attitude;
  Vec3 gps_innovation_ = Vec3::Zero();  // of the latest fix fused or gated
  Estimate<Scalar> estimate_;
};

}  // namespace heliest

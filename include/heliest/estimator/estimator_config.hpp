#pragma once
// Settings of the Estimator loop, in one plain struct; the two filters keep their own structs.

#include <algorithm>
#include <cstdint>
#include <limits>

#include "heliest/attitude/attitude_filter_config.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/recovery_monitor.hpp"
#include "heliest/estimator/rest_detector.hpp"
#include "heliest/ins/normal_gravity.hpp"
#include "heliest/math/types.hpp"
#include "heliest/ins/ins_filter_config.hpp"
#include "heliest/translation/translation_filter_config.hpp"

namespace heliest {

/// When an aiding sensor is isolated and when it is trusted again.
struct SensorHealthConfig {
  /// Marked failed after this many consecutive samples rejected by the chi-square gate (0: never).
  /// At a 99.9 % gate a consistent sensor is gated n times in a row with probability 1e-3^n.
  std::uint16_t fail_after_gated = 5;
  /// A failed sensor is still tested against the gate; this many consecutive consistent samples
  /// restore it (the sample after the last one is fused again).
  std::uint16_t recover_after = 3;
  /// Marked stuck after this many consecutive samples bit-for-bit equal to the previous one (0: no
  /// stuck detector). Off by default: noise-free test feeds and quantised hover data repeat values.
  std::uint16_t stuck_after = 0;
};

/// Which filters navigate once the Estimator has aligned and has a GPS fix (docs/estimator.md,
/// "Two modes").
enum class FilterMode : std::uint8_t {
  decoupled,  ///< the paper's: the attitude filter, then the translational filter on its attitude
  coupled,    ///< one 15-state GPS-aided inertial filter (ins/ins_filter.hpp, docs/ins.md)
};

/// The settings files' names of the modes.
constexpr const char* to_string(FilterMode m) { return m == FilterMode::coupled ? "coupled" : "decoupled"; }

/// The coupled filter's own settings; everything the two modes share (the IMU's noise, the
/// aiding sensors' sigmas and gates, the start's sigmas) is the decoupled filters' (coupled_config()).
template <typename Scalar>
struct CoupledSettings {
  Scalar sigma_accel_bias = Scalar(1e-4);          ///< m/s^3/sqrt(Hz), the accelerometer bias's random walk
  Scalar initial_sigma_accel_bias = Scalar(0.1);   ///< m/s^2 per axis
  /// The GPS antenna in body axes from the IMU, m (the decoupled filters take the fix at the IMU).
  Vector3<Scalar> lever_arm = Vector3<Scalar>::Zero();
  /// The navigation frame's origin on the Earth, its rotation (on: the paper's quartz gyros sense the
  /// Earth's 15 deg/h) and gravity (normal_gravity.hpp; flat_gravity > 0: a simulator's flat Earth).
  ins::NavFrame<Scalar> nav;
  /// Fuse the tilt sensor (inclinometers, or the accelerometer's windows) as an aid: off, since GPS
  /// makes the tilt observable and the specific force is not gravity in a manoeuvre.
  bool tilt_aid = false;
  /// Alignment in flight (docs/ins.md, eqs. I22-I23): with GPS velocity, the coupled filter starts at
  /// the first fix at least alignment_span_us after an earlier one (a window, from the attitude
  /// filter's start, of at most three spans), its tilt from the velocity change against the
  /// accelerometers' integral in the gyros' frame, when the attitude filter's tilt disagrees with it
  /// (the tilt sensors read the vehicle's acceleration too); otherwise from the attitude filter, as
  /// without velocity (the first fix starts it). Off: the first fix starts it from the attitude filter.
  /// HELIEST_NO_FLIGHT_ALIGNMENT (a flash-limited build's switch) compiles it out: off, and refused on.
#ifndef HELIEST_NO_FLIGHT_ALIGNMENT
  bool align_in_flight = true;
#else
  bool align_in_flight = false;
#endif
  TimeUs alignment_span_us = 1000000;
};

template <typename Scalar>
struct EstimatorConfig {
  AttitudeFilterConfig<Scalar> attitude;
  TranslationFilterConfig<Scalar> translation;
  /// The paper's decoupled filters, or the coupled one (settings in `coupled`). A build that defines
  /// HELIEST_NO_COUPLED (the Cortex-M4F firmware's flash) compiles the coupled mode out and refuses
  /// it (bad_noise).
  FilterMode filter = FilterMode::decoupled;
#ifndef HELIEST_NO_COUPLED
  CoupledSettings<Scalar> coupled;
#endif

  // Rates. The paper gives none; these are the C-MIGITS's (100 Hz increments, 1 Hz GPS) and a 10 Hz
  // compass and inclinometers. The IMU drives the base step; the others are fused when due.
  TimeUs imu_period_us = 10000;              ///< nominal IMU interval (a sample's dt of 0 means this)
  TimeUs attitude_sensor_period_us = 100000; ///< nominal compass / inclinometer interval
  TimeUs gps_period_us = 1000000;            ///< nominal GPS interval

  // Timing.
  TimeUs max_latency_us = 300000;  ///< how late an aiding sample may arrive and still be fused
  TimeUs max_imu_gap_us = 200000;  ///< a longer IMU gap re-initialises the estimator
  /// A sensor without a usable sample for this many nominal periods before step()'s `now` is
  /// reported as timed out (the IMU included).
  std::uint32_t timeout_periods = 5;

  // Faults.
  SensorHealthConfig inclinometer_health, compass_health;
  SensorHealthConfig gps_health{3, 2, 0};  // 1 Hz: isolate within 3 s, trust again after 2 good fixes
  /// Per-axis sensor ranges: an IMU sample with an axis at or beyond them (a saturated sensor outputs
  /// its full-scale value) is rejected, counted and bridged like a lost sample. The QRS11-100's
  /// +-100 deg/s; the accelerometers' +-10 g. (AttitudeFilterConfig::max_rate_norm is a different
  /// limit: a sanity bound on the norm of the rate, far above these.)
  Scalar gyro_range_per_axis = Scalar(100.0 * deg);       ///< rad/s
  Scalar accelerometer_range_per_axis = Scalar(10.0 * g0); ///< m/s^2
  /// Attitude divergence monitor (divergence_monitor.hpp): per attitude sensor, the moving average
  /// over its last attitude_nis_window (1..64) fused samples of NIS per degree of freedom (1 when
  /// consistent). Above attitude_nis_limit the attitude covariance is re-opened (0: off). For a
  /// consistent filter the average is chi-square(window dof) / (window dof): with 40 and 3, above
  /// the limit with probability 6.4e-10 per compass sample (1 dof), 6.8e-18 per inclinometer sample.
  Scalar attitude_nis_limit = Scalar(3);
  std::uint16_t attitude_nis_window = 40;
  // Raw vector sensors (Estimator::push(AccelerometerSample), push(MagnetometerSample)): converted
  // to the paper's angles by attitude/vector_sensors.hpp and fused as the inclinometers and the
  // compass (docs/estimator.md, "Raw IMU vectors"). A build that defines HELIEST_NO_VECTOR_SENSORS
  // (a Cortex-M4F's flash, whose firmware has the paper's inclinometers and compass) compiles them
  // out: their samples are counted unused (Status::not_used), and tilt_from_imu is refused (bad_noise).
  /// rad, east positive: true heading = magnetic heading + declination.
  Scalar magnetic_declination = Scalar(0);
  /// The Earth's reference field at the site, north-east-down, in the magnetometer's unit (gauss
  /// for heliest-run's inputs): what a clean magnetometer at rest reads once rotated to NED. Zero:
  /// unknown. heliest-run sets it, with the declination, from the World Magnetic Model
  /// ([estimator] magnetic_model).
  Vector3<Scalar> magnetic_reference_ned = Vector3<Scalar>::Zero();
  /// Take the tilt from the IMU samples' own specific force (their increments or rates averaged over
  /// attitude_sensor_period_us), so that an IMU alone (PX4's sensor_combined) needs no separate
  /// accelerometer stream. Accelerometer samples pushed meanwhile are counted unused.
  bool tilt_from_imu = false;
  /// rad, direction noise of one averaged accelerometer sample (vibration and manoeuvre acceleration
  /// dominate it, not the sensor's white noise); 0: attitude.sigma_gravity.
  Scalar sigma_accelerometer_tilt = Scalar(0);
  /// rad, direction noise of one magnetometer sample (its heading's is this over cos(dip));
  /// 0: attitude.sigma_field.
  Scalar sigma_magnetometer_heading = Scalar(0);
  /// Weights that follow the disturbance (adaptive_noise.hpp): the accelerometer's sigma grows with
  /// the departure of its norm from the predicted specific force's (gain sqrt(2): the RMS tilt of a
  /// disturbance of that size in a random direction), the magnetometer's with the field's departure
  /// from the reference in strength (a fraction, times field_strength_gain, in rad) and in dip (rad,
  /// times field_dip_gain).
  Scalar accelerometer_disturbance_gain = Scalar(1.4142135623730951);
  Scalar field_strength_gain = Scalar(1);
  Scalar field_dip_gain = Scalar(1);
  /// The disturbance each vector sample shows (the inflation of its sigma above) is held as a peak
  /// that decays with this time constant (disturbance_hold.hpp): in a disturbed stretch a sample
  /// that happens to look clean stays weighted down. 0: each sample's own alone.
  TimeUs disturbance_hold_us = 1000000;
  /// Once aligned, each tilt window's mean (less the GPS-aided acceleration, when known) is
  /// low-passed before it is fused, by two first-order stages of this time constant each, in the
  /// frame the gyros alone carry from the alignment (never turned by an update, so the low-pass
  /// does not remember the estimate's corrections): the vehicle's own accelerations of a bounded
  /// velocity average out, gravity stays (tilt_lowpass.hpp). Fused instead of the window itself
  /// where its sigma (the window's, the disturbance it lets through and the gyro frame's drift over
  /// its lag) is the smaller. 0: each window as it is. A build that defines HELIEST_NO_TILT_LOWPASS
  /// compiles it out (a Cortex-M4F's flash) and refuses a non-zero value (bad_noise).
  TimeUs tilt_lowpass_us = 0;
  /// Rest detection (rest_detector.hpp): while the gyro and the specific force are quiet, the mean
  /// gyro rate over each rest window of rest.min_duration observes the gyro bias
  /// (AttitudeFilter::update_zero_rate with attitude.sigma_zero_rate). Off by default: a vehicle
  /// that can hover or cruise as smoothly as it stands (the paper's simulated A109) would be
  /// taken for still. A build that defines HELIEST_NO_REST_DETECTION compiles the detector and
  /// the zero-rate update out (about 2 KB of a Cortex-M4F's flash) and refuses true (bad_noise).
  bool rest_detection = false;
  RestDetectorConfig<Scalar> rest;
  // Alignment and recovery (docs/estimator.md, "Recovery and tilt without a heading").
  /// With a tilt sample but no heading sample for this long, align the tilt alone: heading held on
  /// the gyros, its variance that of an unknown angle, flagged unobserved until a heading sample
  /// aligns it (0: at once; negative: wait for a heading, as the paper's alignment does).
  TimeUs heading_wait_us = 1000000;
  /// Re-align the attitude from the accelerometer and magnetometer when their consistent samples
  /// disagree with the estimate this long (0: never), with at least recovery_min_samples of them
  /// (recovery_monitor.hpp).
  TimeUs recovery_after_us = 2000000;
  std::uint16_t recovery_min_samples = 10;
  /// m/s^2: an accelerometer sample is consistent (reads gravity alone) when its norm is within this
  /// of g0.
  Scalar recovery_gravity_tolerance = Scalar(0.05 * g0);
  /// A magnetometer sample is consistent when its strength is within this fraction of the reference's
  /// and its dip against the accelerometer's vertical within recovery_dip_tolerance (rad) of the
  /// reference dip.
  Scalar recovery_field_tolerance = Scalar(0.05);
  Scalar recovery_dip_tolerance = Scalar(3.0 * deg);
  /// After every step check the quaternion's norm and each filter's P and repair what fails
  /// (integrity.hpp): the quick check (every entry finite, every variance positive) every step; the
  /// full one (symmetric, positive definite: its Cholesky factor) after a step that fused a
  /// measurement and every integrity_full_check_steps-th step.
  bool check_integrity = true;
  std::uint32_t integrity_full_check_steps = 10;
};

/// The coupled filter's settings: its own (c.coupled) and those it shares with the decoupled filters
/// (the IMU's noise and limits, the aiding sensors' sigmas and gates, the start's sigmas).
#ifndef HELIEST_NO_COUPLED
template <typename Scalar>
InsFilterConfig<Scalar> coupled_config(const EstimatorConfig<Scalar>& c) {
  InsFilterConfig<Scalar> f;
  const auto& a = c.attitude;
  const auto& t = c.translation;
  f.sigma_r = a.sigma_r, f.sigma_w = a.sigma_w, f.sigma_q = t.sigma_q;
  f.sigma_accel_bias = c.coupled.sigma_accel_bias;
  f.sigma_gps_position = t.sigma_gps;
  f.sigma_heading = a.sigma_compass, f.sigma_gravity = a.sigma_gravity, f.sigma_field = a.sigma_field;
  f.lever_arm = c.coupled.lever_arm;
  f.gate_gps_position = t.gate_gps, f.gate_gps_fix = t.gate_gps_with_velocity;
  f.gate_heading = a.gate_compass, f.gate_gravity = a.gate_gravity, f.gate_field = a.gate_field_heading;
  f.initial_sigma_attitude = a.initial_sigma_attitude, f.initial_sigma_gyro_bias = a.initial_sigma_bias;
  f.initial_sigma_position = t.initial_sigma_position, f.initial_sigma_velocity = t.initial_sigma_velocity;
  f.initial_sigma_accel_bias = c.coupled.initial_sigma_accel_bias;
  f.nav = c.coupled.nav;
  f.min_dt = std::max(a.min_dt, t.min_dt), f.max_dt = std::min(a.max_dt, t.max_dt);
  f.max_rate_norm = a.max_rate_norm, f.max_specific_force = t.max_specific_force;
  f.min_specific_force = a.min_specific_force;
  return f;
}
#endif

/// Status::ok, or Status::bad_noise when a period, latency, gap, range, the monitor's settings, the
/// declination (outside [-pi, pi] or NaN), the reference field (not finite) or a vector sensor's
/// sigma (negative, NaN or Inf) are out of their domain (the filters validate their own settings).
template <typename Scalar>
constexpr Status validate(const EstimatorConfig<Scalar>& c) {
  const auto pos = [](Scalar x) { return x > Scalar(0) && x < std::numeric_limits<Scalar>::infinity(); };
  const bool ok = c.imu_period_us > 0 && c.attitude_sensor_period_us > 0 && c.gps_period_us > 0 &&
                  c.max_latency_us >= 0 && c.max_imu_gap_us > 0 && c.timeout_periods > 0 && c.integrity_full_check_steps > 0 &&
                  pos(c.gyro_range_per_axis) && pos(c.accelerometer_range_per_axis) &&
                  c.attitude_nis_limit == c.attitude_nis_limit &&  // not NaN
                  c.attitude_nis_window <= 64 && c.inclinometer_health.recover_after > 0 &&
                  c.compass_health.recover_after > 0 && c.gps_health.recover_after > 0 &&
                  c.magnetic_declination >= Scalar(-pi) && c.magnetic_declination <= Scalar(pi) &&
                  is_finite(c.magnetic_reference_ned) &&
                  c.sigma_accelerometer_tilt >= Scalar(0) && c.sigma_magnetometer_heading >= Scalar(0) &&
                  c.sigma_accelerometer_tilt < std::numeric_limits<Scalar>::infinity() &&
                  c.sigma_magnetometer_heading < std::numeric_limits<Scalar>::infinity() &&
                  c.recovery_after_us >= 0 && pos(c.recovery_gravity_tolerance) && pos(c.recovery_field_tolerance) &&
                  pos(c.recovery_dip_tolerance) && c.accelerometer_disturbance_gain >= Scalar(0) &&
                  c.field_strength_gain >= Scalar(0) && c.field_dip_gain >= Scalar(0) &&
                  c.accelerometer_disturbance_gain < std::numeric_limits<Scalar>::infinity() &&
                  c.field_strength_gain < std::numeric_limits<Scalar>::infinity() &&
                  c.field_dip_gain < std::numeric_limits<Scalar>::infinity() && c.disturbance_hold_us >= 0 &&
                  c.tilt_lowpass_us >= 0 &&
                  RestDetector<Scalar>::validate(c.rest) == Status::ok
#ifndef HELIEST_NO_COUPLED
                  && (c.filter == FilterMode::decoupled || c.filter == FilterMode::coupled) &&
                  c.coupled.sigma_accel_bias >= Scalar(0) && c.coupled.sigma_accel_bias < std::numeric_limits<Scalar>::infinity() &&
                  pos(c.coupled.initial_sigma_accel_bias) && is_finite(c.coupled.lever_arm) &&
                  c.coupled.nav.latitude >= Scalar(-pi / 2) && c.coupled.nav.latitude <= Scalar(pi / 2) &&
                  is_finite(c.coupled.nav.height) && c.coupled.nav.flat_gravity >= Scalar(0) &&
                  c.coupled.nav.flat_gravity < std::numeric_limits<Scalar>::infinity() && c.coupled.alignment_span_us > 0
#else
                  && c.filter == FilterMode::decoupled
#endif
#ifdef HELIEST_NO_REST_DETECTION
                  && !c.rest_detection
#endif
#ifdef HELIEST_NO_TILT_LOWPASS
                  && c.tilt_lowpass_us == 0
#endif
#ifdef HELIEST_NO_VECTOR_SENSORS
                  && !c.tilt_from_imu
#endif
#if defined(HELIEST_NO_FLIGHT_ALIGNMENT) && !defined(HELIEST_NO_COUPLED)
                  && !c.coupled.align_in_flight
#endif
      ;
  return ok ? Status::ok : Status::bad_noise;
}

}  // namespace heliest

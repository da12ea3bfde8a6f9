#pragma once
// heliest::Estimator: the paper's two filters composed into a fixed-rate loop (sections 4-5).
// Attitude first: gyro increments propagate the indirect attitude filter, inclinometers and compass
// (or an accelerometer and a magnetometer, converted to their angles) update it. The translational error-state filter integrates the accelerometers rotated by that
// attitude, and GPS fixes update it. Dead reckoning runs beside them.
//
// This file declares the loop; estimator_control.hpp (the base step, alignment, integrity, the
// published estimate), estimator_fusion.hpp (the aiding samples, health and reset policy) and
// estimator_vectors.hpp (the raw accelerometer and magnetometer vectors) define it, ordering the parts (docs/estimator.md, "The parts"): input_queues.hpp, imu_check.hpp,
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
#include <cstdint>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/estimator/accounting.hpp"
#include "heliest/estimator/alignment.hpp"
#include "heliest/estimator/dead_reckoning.hpp"
#include "heliest/estimator/disturbance_hold.hpp"
#include "heliest/estimator/divergence_monitor.hpp"
#include "heliest/estimator/estimate.hpp"
#include "heliest/estimator/estimator_config.hpp"
#include "heliest/estimator/fault_policy.hpp"
#include "heliest/estimator/imu_check.hpp"
#include "heliest/estimator/input_queues.hpp"
#include "heliest/estimator/integrity_guard.hpp"
#include "heliest/estimator/realignment.hpp"
#include "heliest/estimator/recovery_monitor.hpp"
#include "heliest/estimator/sensor_health.hpp"
#include "heliest/estimator/step_history.hpp"
#include "heliest/estimator/tilt_lowpass.hpp"
#include "heliest/estimator/vector_average.hpp"
#include "heliest/translation/translation_filter.hpp"
#ifndef HELIEST_NO_COUPLED  // a flash-limited build's switch (estimator_config.hpp)
#include "heliest/estimator/coupled_aiding.hpp"
#endif
#if !defined(HELIEST_NO_COUPLED) && !defined(HELIEST_NO_FLIGHT_ALIGNMENT)  // estimator_config.hpp
#define HELIEST_FLIGHT_ALIGNMENT 1
#include "heliest/ins/ins_flight_alignment.hpp"
#endif

namespace heliest {

template <typename Scalar, std::size_t ImuCapacity = 16, std::size_t AidingCapacity = 4, std::size_t HistoryLength = 32>
class Estimator {
 public:
  using Config = EstimatorConfig<Scalar>;
  using Quat = Quaternion<Scalar>;
  using Vec3 = Vector3<Scalar>;

  explicit Estimator(const Config& config = Config());

  /// Status::ok, or why the config is unusable (then initialise() refuses and nothing aligns).
  Status config_status() const { return config_status_; }

  /// Producer side (one producer per sensor, any thread): false when the sensor's ring is full.
  /// Samples: ImuSample, InclinometerSample, CompassSample, GpsSample, AccelerometerSample (the tilt
  /// sensor, averaged over attitude_sensor_period_us, in place of the inclinometers) and
  /// MagnetometerSample (the heading sensor, tilt-compensated with the attitude at its time, in
  /// place of the compass). Feed one tilt and one heading source, not both kinds.
  template <typename Sample>
  bool push(const Sample& s) { return inputs_.push(s); }

  /// The loop (section 4): every queued IMU sample is one base step, then every aiding sample the
  /// IMU has reached is fused in time order; the estimate is published with timeouts against now.
  const Estimate<Scalar>& step(TimeUs now);

  /// Skips the alignment: starts the mode's filters and dead reckoning at a known state.
  Status initialise(const Quat& q0, const Vec3& r0, const Vec3& u0 = Vec3::Zero());

  const Estimate<Scalar>& estimate() const { return estimate_; }
  /// The decoupled mode's filters. In the coupled mode the attitude filter runs from the alignment
  /// to the first GPS fix, which starts the coupled filter from it; the translational filter does not run.
  const AttitudeFilter<Scalar>& attitude_filter() const { return attitude_; }
  const TranslationFilter<Scalar>& translation_filter() const { return translation_; }
#ifndef HELIEST_NO_COUPLED
  /// The coupled mode's filter (initialised from the first GPS fix after the alignment).
  const InsFilter<Scalar>& coupled_filter() const { return ins_; }
#endif
  const DeadReckoning<Scalar>& dead_reckoning() const { return dr_; }
  const Config& config() const { return config_; }
  EstimatorMode mode() const { return mode_; }

 private:
  // ---- the base step: one IMU sample propagates both filters and dead reckoning (eqs. 3-5, 10-13)

  void process_imu(const ImuSample<Scalar>& s);

  /// The attitude decides whether the step is taken; a translational step the filter refuses
  /// (absurd specific force) is counted there and flagged.
  Status propagate(const Vec3& dtheta, const Vec3& dvel, bool rates, Scalar dt);

  // ---- aiding samples (eqs. 14-16): order and staleness, alignment, stuck, gate, health

  void fuse(Queue k);

  /// Order, staleness (against the IMU's time) and finiteness; true when the sample may be used.
  bool admissible(Sensor k, TimeUs t, bool finite);

  /// Marks the sample used (for order and timeouts).
  void mark_used(Sensor k, TimeUs t) { have_last_[index(k)] = true, status(k).last_time_us = t; }

  /// The stuck detector; true when the sample is stuck (counted, dropped).
  bool stuck(Sensor k, const Vec3& value);

  /// Inclinometers or compass: align with the sample, or update against the attitude at its time.
  template <typename Align, typename Update>
  void fuse_attitude_sensor(Sensor k, TimeUs t, const Vec3& value, const Align& align, const Update& update);

  /// The same after admissible(): stuck, alignment or the update against the attitude at t.
  template <typename Align, typename Update>
  void apply_attitude_sensor(Sensor k, TimeUs t, const Vec3& value, const Align& align, const Update& update);

  // ---- raw vectors (estimator_vectors.hpp): accelerometer as the tilt sensor, magnetometer as
  // the heading sensor, both through attitude/vector_sensors.hpp

  /// One accelerometer sample: checked (counted invalid when NaN, zero or beyond its range), then
  /// into the window's average; a completed window is fused as an inclinometer sample.
  void take_accelerometer(const AccelerometerSample<Scalar>& s);

  /// tilt_from_imu: the IMU sample's own specific force (over its interval dt) into the average,
  /// turned into navigation axes by C_bn (the identity while aligning: the windows are in body axes).
  void take_imu_tilt(const ImuSample<Scalar>& s, Scalar dt, const Matrix3<Scalar>& C_bn);

  /// A disturbance angle, NaN (no information) read as none.
  static Scalar known(Scalar x);

  /// rest_detection: one IMU sample into the rest detector; each rest window's mean rate is a
  /// zero-rate update of the gyro bias.
  void detect_rest(const ImuSample<Scalar>& s, Scalar dt);

  /// Forgets the open tilt window, the previous window's mean and the tilt votes (the windows'
  /// navigation axes have turned).
  void forget_tilt_windows();

  /// The same and the recovery timers (the attitude has jumped or the windows change axes).
  void restart_tilt_windows();
  /// The tilt low-pass's gyro frame is no longer the gyros' alone (a gap, a saturation, a restart).
  void forget_gyro_frame();

  /// A completed window: its mean as the gravity direction, fused on the inclinometers' slot.
  void fuse_tilt(const typename VectorAverage<Scalar>::Window& w);

  /// One magnetometer sample: the heading at the roll and pitch of its time, fused as a compass.
  void fuse_magnetometer(const MagnetometerSample<Scalar>& s);

  void fuse_gps(const GpsSample<Scalar>& s);

  /// Runs update on the live filter, or, while the sensor is failed, on a copy (tested against the
  /// gate, state untouched: Status::isolated), then lets the health machine judge. True when fused.
  template <typename Filter, typename Update>
  bool fuse_with_health(Sensor k, Filter& filter, const Update& update);

  /// Sensors failing together implicate the attitude (fault_policy.hpp).
  void suspect_attitude();

  void reopen_attitude();

  /// The attitude at time t: the current one within the current step, else the recorded one.
  Quat attitude_at(TimeUs t, SensorStatus& st);

  /// The same without counting: the recorded attitude of the step containing t, else the current.
  Quat attitude_record(TimeUs t) const;

  // ---- alignment, re-initialisation, integrity

  /// A tilt or heading sample has gone into the alignment (at time t): start the attitude filter when
  /// both are in, or the tilt alone after heading_wait_us.
  void try_align(Sensor k, TimeUs t);

  // ---- recovery and a late heading (realignment.hpp, recovery_monitor.hpp)

  /// Rotates the attitude (and the recorded ones) about the vertical by dpsi; the heading's variance
  /// becomes sigma^2 and its correlations vanish. The heading is aligned from then on.
  void align_heading(Scalar dpsi, Scalar sigma);

  /// Re-levels the attitude to the specific force f measured at t (the smallest rotation), with the
  /// tilt's variance sigma^2 and the heading unobserved until the next heading sample aligns it.
  void realign_tilt(TimeUs t, const Vec3& f, Scalar sigma);

  /// The variance of the attitude error about the navigation vertical (rad^2).
  Scalar heading_variance() const;

  /// The attitude covariance of a new start: tilt from the configuration, heading unobserved unless aligned.
  Matrix6<Scalar> start_covariance(const Quat& q, bool heading) const;

  /// After an update of reference k at t: feeds its timer; true when the reference has disagreed
  /// long enough to re-align.
  bool outvoted(DisagreementTimer& timer, Sensor k, TimeUs t, bool consistent);

  /// The accelerometer reads gravity alone (recovery_gravity_tolerance), and agrees with the field's
  /// dip when a magnetometer is in use.
  bool gravity_consistent(TimeUs t, const Vec3& f) const;

  /// The field has the reference's strength and, against the latest accelerometer vertical, its dip.
  bool field_consistent(const Vec3& m) const;

  /// The reference field: magnetic_reference_ned when configured, else learned from the sample m
  /// (its strength, its dip against the latest accelerometer vertical) with the configured
  /// declination. False while it cannot be learned yet (no accelerometer vertical).
  bool learn_field(const Vec3& m);

  void start_translation(const GpsSample<Scalar>& s);

  /// After an IMU gap too long to bridge: align again; in flight, carry the velocity (alignment.hpp).
  void reinitialise();

  void check_integrity(CovarianceCheck depth);

  // ---- the coupled mode (estimator_coupled.hpp; stubs where HELIEST_NO_COUPLED compiles it out)

  /// The coupled filter is navigating (the coupled mode after its first GPS fix).
  bool coupled_navigating() const;
  /// The base step of the coupled filter (and dead reckoning).
  Status propagate_coupled(const Vec3& dtheta, const Vec3& dvel, bool rates, Scalar dt);
  /// The step history's record of the step just taken, of whichever filters navigate.
  void record_step(TimeUs t, Scalar dt);
  /// The attitude now: the coupled filter's when it navigates, else the attitude filter's.
  Quat current_attitude() const;
  /// The coupled mode's first fix: the coupled filter from the attitude filter and the fix, with the
  /// velocity u0 and the position and velocity variances d start_translation() worked out.
  Status start_coupled(const GpsSample<Scalar>& s, const Vec3& u0, const Vector6<Scalar>& d);
  /// The coupled mode's alignment in flight (ins_flight_alignment.hpp) at a fix with velocity while
  /// waiting for the start, d as start_coupled's: true when it took the fix (a window opened or still
  /// open, or the coupled filter started with the tilt of eq. I22); false when the fix is to start the
  /// coupled filter from the attitude filter (no velocity, the setting off, or the two tilts agree).
  bool align_in_flight(const GpsSample<Scalar>& s, const Vector6<Scalar>& d);
  /// The start's common end: dead reckoning's position from the fix, navigating, the fix counted.
  void now_navigating(const GpsSample<Scalar>& s);
  /// The vehicle's acceleration, fix to fix, from the aided velocity u_fix (variance var_u per axis)
  /// at t: what a tilt sensor reads beside gravity.
  void observe_gps_velocity(TimeUs t, const Vec3& u_fix, Scalar var_u);
  /// The coupled filter's epoch of a sample at t inside step j back (j >= 0): the recorded attitude,
  /// the nominal position and velocity at t, the time since (eq. I21); the biases the present ones.
#ifndef HELIEST_NO_COUPLED
  typename InsFilter<Scalar>::Epoch coupled_epoch(long j, TimeUs t) const;
#endif
  /// A fix of the coupled mode at its time (inside step j back), through the health machine.
  void fuse_gps_coupled(const GpsSample<Scalar>& s, long j);
  /// An attitude sensor's update of the coupled filter at time t (the tilt sensor only as an aid).
  template <typename Update>
  void fuse_coupled(Sensor k, TimeUs t, const Update& update);
  /// Re-opens the coupled filter's attitude (and, translation_too, its velocity and position) to the
  /// start's covariance, its heading unobserved unless aligned.
  void reopen_coupled(bool translation_too);
  /// The coupled filter's integrity (integrity_guard.hpp); false when it was lost.
  bool guard_coupled(CovarianceCheck depth);
  /// The coupled filter's state into the Estimate.
  void publish_coupled();

  // ---- accounting and the published estimate

  SensorStatus& status(Sensor k) { return sensors_[index(k)]; }
  void latch(std::uint32_t flag) { estimate_.flags_latched |= flag; }

  void publish(TimeUs now);

  Config config_;
  Status config_status_ = Status::ok;
  AttitudeFilter<Scalar> attitude_;
  TranslationFilter<Scalar> translation_;
#ifndef HELIEST_NO_COUPLED
  CoupledAiding<Scalar> ins_;
  Vec3 coupled_velocity_before_ = Vec3::Zero();  // the coupled filter's velocity before the step (its acceleration)
#endif
#ifdef HELIEST_FLIGHT_ALIGNMENT
  ins::GyroFrameIntegral<Scalar> gyro_frame_;     // eq. I22's, from the attitude filter's start to the coupled one's
  ins::VelocityFix<Scalar> first_fix_;            // the open window of the alignment in flight, and its time
  TimeUs first_fix_us_ = 0;
  bool have_first_fix_ = false;
#endif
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
  VectorAverage<Scalar> tilt_average_;  // accelerometer (or, tilt_from_imu, IMU) specific force:
                                        // navigation axes once aligned, body axes while aligning
  DisturbanceHold<Scalar> accel_hold_, field_hold_;  // the vector sensors' recent disturbance (rad)
  RestDetector<Scalar> rest_;
  Vec3 prev_tilt_mean_ = Vec3::Zero();  // the previous tilt window's mean, navigation axes
  bool have_prev_tilt_ = false;
#ifndef HELIEST_NO_TILT_LOWPASS  // a flash-limited build's switch (estimator_config.hpp)
  TiltLowpass<Scalar> tilt_lowpass_;     // config_.tilt_lowpass_us
#endif
  Vec3 prev_lowpass_mean_ = Vec3::Zero();  // the previous low-passed mean, navigation axes
  bool have_prev_lowpass_ = false;
  Vec3 rest_sum_ = Vec3::Zero();  // the open rest window's rate integral (rad) and span (s)
  Scalar rest_span_ = Scalar(0);
  struct TiltVotes {  // the consistent, disagreeing tilt windows of the running disagreement
    Vec3 sum_nav = Vec3::Zero();  // their means in navigation axes, summed
    std::uint32_t count = 0;
  } tilt_votes_;
  TimeUs last_accelerometer_us_ = 0;    // the raw samples' order
  bool have_accelerometer_ = false;
  bool heading_aligned_ = false;                 // a heading source has aligned the heading
  DisagreementTimer tilt_timer_, heading_timer_;  // recovery
  Vec3 last_f_ = Vec3::Zero(), last_m_ = Vec3::Zero();  // the latest tilt window's mean, magnetometer sample
  TimeUs last_f_us_ = 0;
  bool have_f_ = false, have_m_ = false;
  Vec3 field_ref_ = Vec3::Zero();  // the reference field, NED (the magnetometer's unit)
  Scalar field_strength_ = Scalar(0), field_dip_ = Scalar(0);
  bool have_field_ref_ = false;
  TimeUs last_gps_fused_us_ = 0;
  Vec3 last_gps_velocity_ = Vec3::Zero(), gps_acceleration_ = Vec3::Zero();  // the vehicle's acceleration, fix to fix
  TimeUs gps_acceleration_us_ = 0, gps_velocity_us_ = 0;
  bool have_gps_velocity_ = false, have_gps_acceleration_ = false;
  EstimatorMode mode_ = EstimatorMode::waiting_for_attitude;
  Vec3 gps_innovation_ = Vec3::Zero();  // of the latest fix fused or gated
  Estimate<Scalar> estimate_;
};

}  // namespace heliest

#include "heliest/estimator/estimator_control.hpp"
#include "heliest/estimator/estimator_fusion.hpp"
#include "heliest/estimator/estimator_vectors.hpp"
#include "heliest/estimator/estimator_recovery.hpp"
#include "heliest/estimator/estimator_coupled.hpp"

#ifdef HELIEST_EXTERN_TEMPLATES
namespace heliest {
// Instantiated once, in the project's heliest_instances library (src/instances/).
extern template class Estimator<float>;
extern template class Estimator<double>;
}  // namespace heliest
#endif

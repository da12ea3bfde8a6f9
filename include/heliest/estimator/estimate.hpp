#pragma once
// What Estimator::step() returns: the state, its uncertainty, dead reckoning beside it, and the
// health of every input.

#include <cstdint>

#include "heliest/common/status.hpp"
#include "heliest/common/time.hpp"
#include "heliest/math/euler.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// A sensor's health as the status frame reports it (two bits per aiding sensor).
enum class SensorHealth : std::uint8_t {
  ok = 0,         ///< samples arriving and fused
  timed_out = 1,  ///< no usable sample for timeout_periods nominal periods
  failed = 2,     ///< gated fail_after_gated times in a row: isolated, tested but not fused
  stuck = 3,      ///< the same value stuck_after times in a row: isolated until it changes
};

/// Per-sensor accounting. Every sample handed to push() ends in exactly one of: fused, gated,
/// invalid, saturated, stale, out_of_order, unused, isolated, stuck, averaged, dropped (ring full),
/// or still queued. Accelerometer samples count on the inclinometers' slot (the tilt sensor),
/// magnetometer samples on the compass's (the heading sensor).
struct SensorStatus {
  std::uint32_t received = 0;      ///< push() calls
  std::uint32_t dropped = 0;       ///< ring buffer full: not stored
  std::uint32_t fused = 0;         ///< used by a filter (IMU: propagated)
  std::uint32_t gated = 0;         ///< rejected by the chi-square gate
  std::uint32_t invalid = 0;       ///< NaN/Inf, absurd values, singular innovation
  std::uint32_t stale = 0;         ///< older than the latency the estimator can reach back
  std::uint32_t out_of_order = 0;  ///< time tag not after the previous sample's: duplicate or reordered
  std::uint32_t late = 0;          ///< of the fused: after later IMU steps (through the history)
  std::uint32_t unused = 0;        ///< arrived before the estimator could use it (not aligned yet), or of a
                                   ///< sensor the mode does not fuse (Status::not_used)
  std::uint32_t saturated = 0;     ///< IMU: a gyro or accelerometer axis at or beyond its range (lost sample)
  std::uint32_t isolated = 0;      ///< passed the gate while the sensor was failed: tested, not fused
  std::uint32_t stuck = 0;         ///< repeated a stuck value: not fused
  /// Accelerometer: merged into the average of its window (the attitude-sensor period); the average
  /// is one sample, whose outcome is counted in the other buckets, the rest of the window here.
  std::uint32_t averaged = 0;
  std::uint32_t failures = 0;      ///< times the sensor was marked failed (gated persistently)
  std::uint32_t recoveries = 0;    ///< times it recovered (recover_after consistent innovations)
  Status last = Status::not_initialised;  ///< outcome of the latest sample
  float last_nis = 0.0f;   ///< normalised innovation squared of the latest update (fused or gated)
  std::uint8_t nis_dof = 0;  ///< its degrees of freedom (chi-square dof when consistent)
  TimeUs last_time_us = 0;                ///< time tag of the latest sample that was used
  bool timed_out = true;                  ///< now: no usable sample for timeout_periods nominal periods
  bool failed = false;                    ///< now: isolated, gated persistently, not fused until it recovers
  bool is_stuck = false;                  ///< now: isolated, repeating one value

  SensorHealth health() const {
    if (is_stuck) return SensorHealth::stuck;
    if (failed) return SensorHealth::failed;
    return timed_out ? SensorHealth::timed_out : SensorHealth::ok;
  }
};

enum class EstimatorMode : std::uint8_t {
  waiting_for_attitude,  ///< needs one inclinometer and one compass sample to align
  waiting_for_position,  ///< attitude running; needs a GPS fix to start the translational filter
  navigating,            ///< both filters running (the coupled mode: the coupled filter)
};

/// Health flags (bit set = condition present). Two words: Estimate::flags_now holds the conditions
/// true at this step (timeouts, isolated sensors), Estimate::flags_latched those that happened at
/// least once since start (never cleared). Each bit belongs to one word only; the bit positions are
/// distinct so that flags_now | flags_latched is the old single word.
enum EstimatorFlag : std::uint32_t {
  flag_imu_gap = 1u << 0,            ///< latched: an IMU gap above max_imu_gap_us forced a re-initialisation
  flag_imu_timeout = 1u << 1,        ///< now: no IMU sample for timeout_periods periods before `now`
  flag_inclinometer_timeout = 1u << 2, ///< now
  flag_compass_timeout = 1u << 3,      ///< now
  flag_gps_timeout = 1u << 4,          ///< now
  flag_samples_dropped = 1u << 5,    ///< latched: some ring buffer overflowed
  flag_bad_input = 1u << 6,          ///< latched: some sample was invalid
  flag_inclinometer_failed = 1u << 7,  ///< now: inclinometers failed or stuck (isolated)
  flag_compass_failed = 1u << 8,       ///< now: compass failed or stuck (isolated)
  flag_gps_failed = 1u << 9,           ///< now: GPS failed or stuck (isolated)
  flag_imu_saturated = 1u << 10,       ///< latched: some IMU sample was beyond the gyro or accelerometer range
  flag_covariance_repaired = 1u << 11, ///< latched: a P or the quaternion failed the integrity check and was repaired
  flag_attitude_reset = 1u << 12,      ///< latched: the attitude was suspected and its P re-opened
  flag_heading_unobserved = 1u << 13,  ///< now: no heading source aligned, or it is failed or timed out: heading on the gyros alone
  flag_attitude_realigned = 1u << 14,  ///< latched: the attitude was re-aligned from its references (recovery from a large error)
};

/// The bits of each word.
inline constexpr std::uint32_t flags_now_mask = flag_imu_timeout | flag_inclinometer_timeout | flag_compass_timeout |
                                                flag_gps_timeout | flag_inclinometer_failed | flag_compass_failed |
                                                flag_gps_failed | flag_heading_unobserved;
inline constexpr std::uint32_t flags_latched_mask = flag_imu_gap | flag_samples_dropped | flag_bad_input |
                                                    flag_imu_saturated | flag_covariance_repaired | flag_attitude_reset |
                                                    flag_attitude_realigned;

template <typename Scalar>
struct Estimate {
  TimeUs time_us = 0;  ///< time of validity: the last IMU step
  TimeUs now_us = 0;   ///< the `now` step() was given (timeouts are judged against it)
  EstimatorMode mode = EstimatorMode::waiting_for_attitude;
  std::uint32_t flags_now = 0;      ///< EstimatorFlag bits true at this step (flags_now_mask)
  std::uint32_t flags_latched = 0;  ///< EstimatorFlag bits set once since start (flags_latched_mask)
  std::uint32_t steps = 0;  ///< IMU steps taken
  std::uint32_t imu_gaps = 0;       ///< IMU gaps bridged by holding the last sample
  std::uint32_t reinitialisations = 0;  ///< re-alignments after gaps beyond max_imu_gap_us
  std::uint32_t covariance_repairs = 0;  ///< integrity repairs of either filter (see integrity.hpp)
  std::uint32_t attitude_resets = 0;     ///< attitude covariance re-opened (sensors failing together, NIS too high)
  std::uint32_t attitude_realignments = 0;  ///< attitude re-aligned from the references (tilt, or heading alone)
  std::uint32_t in_flight_alignments = 0;  ///< coupled starts with the tilt from GPS velocity (the tilt sensors' disagreed)
  std::uint32_t translation_resets = 0;  ///< translational covariance re-opened (GPS failing with an attitude sensor)

  // Kalman filters.
  Quaternion<Scalar> attitude;           ///< JPL, navigation to body
  Euler<Scalar> euler;                   ///< roll, pitch, yaw (rad)
  Vector3<Scalar> rate = Vector3<Scalar>::Zero();       ///< bias-corrected body rate, rad/s
  Vector3<Scalar> gyro_bias = Vector3<Scalar>::Zero();  ///< rad/s
  Vector3<Scalar> accel_bias = Vector3<Scalar>::Zero(); ///< m/s^2, body axes (the coupled mode's; 0 in the decoupled)
  Vector3<Scalar> position = Vector3<Scalar>::Zero();   ///< m, NED about the origin
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();   ///< m/s, NED
  Vector6<Scalar> attitude_variance = Vector6<Scalar>::Zero();     ///< diag P: delta-theta (rad^2), delta-b ((rad/s)^2)
  Vector6<Scalar> translation_variance = Vector6<Scalar>::Zero();  ///< diag P: delta-r (m^2), delta-u ((m/s)^2)

  // Dead reckoning, for comparison (the paper's baseline).
  Quaternion<Scalar> dr_attitude;
  Vector3<Scalar> dr_position = Vector3<Scalar>::Zero();
  Vector3<Scalar> dr_velocity = Vector3<Scalar>::Zero();

  SensorStatus imu, inclinometer, compass, gps;
};

}  // namespace heliest

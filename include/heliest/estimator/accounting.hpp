#pragma once
// From what happened to the published Estimate: the per-sensor accounting (every sample ends in
// exactly one bucket, and its outcome is SensorStatus::last), a sensor's health, timeout and flags,
// and the state of the filters and dead reckoning.

#include <cstddef>
#include <cstdint>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/estimator/dead_reckoning.hpp"
#include "heliest/estimator/estimate.hpp"
#include "heliest/estimator/sensor_health.hpp"
#include "heliest/translation/translation_filter.hpp"

namespace heliest {

/// One sample's outcome: into its bucket, and the sensor's latest status.
inline void count(SensorStatus& st, Status outcome, std::uint32_t& bucket) {
  st.last = outcome;
  ++bucket;
}

/// The outcome of an update (or, while the sensor is isolated, of its test on a copy): fused,
/// gated, isolated (passed while isolated) or invalid; the NIS of every gate test.
template <typename Result>
void count_update(SensorStatus& st, const Result& r, bool isolated) {
  if (r.status == Status::ok || r.status == Status::rejected_by_gate) {
    st.last_nis = float(r.nis);
    st.nis_dof = std::uint8_t(r.innovation.size());
  }
  if (r.status == Status::ok) count(st, isolated ? Status::isolated : Status::ok, isolated ? st.isolated : st.fused);
  else count(st, r.status, r.status == Status::rejected_by_gate ? st.gated : st.invalid);
}

/// Sensor i's (0 IMU, 1 inclinometers, 2 compass, 3 GPS) health, timeout and flags at `now`.
inline void publish_sensor(std::size_t i, SensorStatus& st, const SensorHealthMachine& h, bool have_sample,
                           TimeUs last_us, TimeUs now, TimeUs timeout, std::uint32_t& flags_now,
                           std::uint32_t& flags_latched) {
  constexpr std::uint32_t timeout_flags[] = {flag_imu_timeout, flag_inclinometer_timeout, flag_compass_timeout,
                                             flag_gps_timeout};
  constexpr std::uint32_t failed_flags[] = {0, flag_inclinometer_failed, flag_compass_failed, flag_gps_failed};
  st.failed = h.failed(), st.is_stuck = h.is_stuck();
  st.failures = h.failures(), st.recoveries = h.recoveries();
  st.timed_out = timed_out(have_sample, last_us, now, timeout);
  if (st.timed_out) flags_now |= timeout_flags[i];
  if (st.failed || st.is_stuck) flags_now |= failed_flags[i];
  if (st.dropped) flags_latched |= flag_samples_dropped;
  if (st.invalid) flags_latched |= flag_bad_input;
}

/// The filters' and dead reckoning's state into the Estimate.
template <typename Scalar>
void publish_state(Estimate<Scalar>& e, const AttitudeFilter<Scalar>& a, const TranslationFilter<Scalar>& t,
                   const DeadReckoning<Scalar>& dr) {
  e.attitude = a.quaternion();
  e.euler = a.euler();
  e.rate = a.rate();
  e.gyro_bias = a.bias();
  e.attitude_variance = a.covariance().diagonal();
  e.position = t.position();
  e.velocity = t.velocity();
  e.translation_variance = t.covariance().diagonal();
  e.dr_attitude = dr.quaternion();
  e.dr_position = dr.position();
  e.dr_velocity = dr.velocity();
}

}  // namespace heliest

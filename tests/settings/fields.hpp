#pragma once
// The tests' own map of every settings key to its struct member, written by hand from the structs
// (independent of src/settings/keys.cpp), and a count of an aggregate's members, so that a member
// added to a struct without a key fails a test.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "settings/settings.hpp"

namespace settings_test {

using heliest::settings::Settings;

enum class Kind { real, time_us, u16, u32, boolean, vec3, mat3, string, filter };

struct Field {
  const char* table;
  const char* name;
  Kind kind;
  void* (*member)(Settings&);
};

#define F(table, name, kind, path) \
  Field { table, name, Kind::kind, [](Settings& s) -> void* { return &s.path; } }

inline const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      F("attitude", "sigma_r", real, estimator.attitude.sigma_r),
      F("attitude", "sigma_w", real, estimator.attitude.sigma_w),
      F("attitude", "sigma_gyro_scale", real, estimator.attitude.sigma_gyro_scale),
      F("attitude", "sigma_inclinometer", real, estimator.attitude.sigma_inclinometer),
      F("attitude", "sigma_compass", real, estimator.attitude.sigma_compass),
      F("attitude", "sigma_attitude", real, estimator.attitude.sigma_attitude),
      F("attitude", "gate_inclinometer", real, estimator.attitude.gate_inclinometer),
      F("attitude", "gate_compass", real, estimator.attitude.gate_compass),
      F("attitude", "gate_attitude", real, estimator.attitude.gate_attitude),
      F("attitude", "sigma_gravity", real, estimator.attitude.sigma_gravity),
      F("attitude", "sigma_field", real, estimator.attitude.sigma_field),
      F("attitude", "sigma_zero_rate", real, estimator.attitude.sigma_zero_rate),
      F("attitude", "gate_gravity", real, estimator.attitude.gate_gravity),
      F("attitude", "gate_field", real, estimator.attitude.gate_field),
      F("attitude", "gate_field_heading", real, estimator.attitude.gate_field_heading),
      F("attitude", "gate_zero_rate", real, estimator.attitude.gate_zero_rate),
      F("attitude", "min_specific_force", real, estimator.attitude.min_specific_force),
      F("attitude", "min_field_ratio", real, estimator.attitude.min_field_ratio),
      F("attitude", "euler_singularity_margin", real, estimator.attitude.euler_singularity_margin),
      F("attitude", "initial_sigma_attitude", real, estimator.attitude.initial_sigma_attitude),
      F("attitude", "initial_sigma_bias", real, estimator.attitude.initial_sigma_bias),
      F("attitude", "max_rate_norm", real, estimator.attitude.max_rate_norm),
      F("attitude", "min_dt", real, estimator.attitude.min_dt),
      F("attitude", "max_dt", real, estimator.attitude.max_dt),
      F("attitude", "unit_tolerance", real, estimator.attitude.unit_tolerance),
      F("translation", "sigma_q", real, estimator.translation.sigma_q),
      F("translation", "sigma_gps", real, estimator.translation.sigma_gps),
      F("translation", "gravity", real, estimator.translation.gravity),
      F("translation", "gate_gps", real, estimator.translation.gate_gps),
      F("translation", "gate_gps_with_velocity", real, estimator.translation.gate_gps_with_velocity),
      F("translation", "initial_sigma_position", real, estimator.translation.initial_sigma_position),
      F("translation", "initial_sigma_velocity", real, estimator.translation.initial_sigma_velocity),
      F("translation", "fixed_gain", boolean, estimator.translation.fixed_gain),
      F("translation", "gps_period", real, estimator.translation.gps_period),
      F("translation", "min_dt", real, estimator.translation.min_dt),
      F("translation", "max_dt", real, estimator.translation.max_dt),
      F("translation", "max_specific_force", real, estimator.translation.max_specific_force),
      F("translation", "orthonormal_tolerance", real, estimator.translation.orthonormal_tolerance),
      F("estimator", "imu_period_us", time_us, estimator.imu_period_us),
      F("estimator", "attitude_sensor_period_us", time_us, estimator.attitude_sensor_period_us),
      F("estimator", "gps_period_us", time_us, estimator.gps_period_us),
      F("estimator", "max_latency_us", time_us, estimator.max_latency_us),
      F("estimator", "max_imu_gap_us", time_us, estimator.max_imu_gap_us),
      F("estimator", "timeout_periods", u32, estimator.timeout_periods),
      F("estimator", "gyro_range_per_axis", real, estimator.gyro_range_per_axis),
      F("estimator", "accelerometer_range_per_axis", real, estimator.accelerometer_range_per_axis),
      F("estimator", "attitude_nis_limit", real, estimator.attitude_nis_limit),
      F("estimator", "attitude_nis_window", u16, estimator.attitude_nis_window),
      F("estimator", "check_integrity", boolean, estimator.check_integrity),
      F("estimator", "integrity_full_check_steps", u32, estimator.integrity_full_check_steps),
      F("estimator", "magnetic_declination", real, estimator.magnetic_declination),
      F("estimator", "magnetic_reference_ned", vec3, estimator.magnetic_reference_ned),
      F("estimator", "magnetic_model", string, magnetic.magnetic_model),
      F("estimator", "magnetic_date", real, magnetic.magnetic_date),
      F("estimator", "tilt_from_imu", boolean, estimator.tilt_from_imu),
      F("estimator", "sigma_accelerometer_tilt", real, estimator.sigma_accelerometer_tilt),
      F("estimator", "sigma_magnetometer_heading", real, estimator.sigma_magnetometer_heading),
      F("estimator", "accelerometer_disturbance_gain", real, estimator.accelerometer_disturbance_gain),
      F("estimator", "field_strength_gain", real, estimator.field_strength_gain),
      F("estimator", "field_dip_gain", real, estimator.field_dip_gain),
      F("estimator", "disturbance_hold_us", time_us, estimator.disturbance_hold_us),
      F("estimator", "tilt_lowpass_us", time_us, estimator.tilt_lowpass_us),
      F("estimator", "rest_detection", boolean, estimator.rest_detection),
      F("estimator", "rest_max_rate", real, estimator.rest.max_rate),
      F("estimator", "rest_max_specific_force_deviation", real, estimator.rest.max_specific_force_deviation),
      F("estimator", "rest_min_duration", real, estimator.rest.min_duration),
      F("estimator", "rest_lowpass_time_constant", real, estimator.rest.lowpass_time_constant),
      F("estimator", "heading_wait_us", time_us, estimator.heading_wait_us),
      F("estimator", "recovery_after_us", time_us, estimator.recovery_after_us),
      F("estimator", "recovery_min_samples", u16, estimator.recovery_min_samples),
      F("estimator", "recovery_gravity_tolerance", real, estimator.recovery_gravity_tolerance),
      F("estimator", "recovery_field_tolerance", real, estimator.recovery_field_tolerance),
      F("estimator", "recovery_dip_tolerance", real, estimator.recovery_dip_tolerance),
      F("estimator", "filter", filter, estimator.filter),
      F("coupled", "sigma_accel_bias", real, estimator.coupled.sigma_accel_bias),
      F("coupled", "initial_sigma_accel_bias", real, estimator.coupled.initial_sigma_accel_bias),
      F("coupled", "lever_arm", vec3, estimator.coupled.lever_arm),
      F("coupled", "latitude", real, estimator.coupled.nav.latitude),
      F("coupled", "height", real, estimator.coupled.nav.height),
      F("coupled", "earth_rotation", boolean, estimator.coupled.nav.earth_rotation),
      F("coupled", "flat_gravity", real, estimator.coupled.nav.flat_gravity),
      F("coupled", "tilt_aid", boolean, estimator.coupled.tilt_aid),
      F("coupled", "align_in_flight", boolean, estimator.coupled.align_in_flight),
      F("coupled", "alignment_span_us", time_us, estimator.coupled.alignment_span_us),
      F("health.inclinometer", "fail_after_gated", u16, estimator.inclinometer_health.fail_after_gated),
      F("health.inclinometer", "recover_after", u16, estimator.inclinometer_health.recover_after),
      F("health.inclinometer", "stuck_after", u16, estimator.inclinometer_health.stuck_after),
      F("health.compass", "fail_after_gated", u16, estimator.compass_health.fail_after_gated),
      F("health.compass", "recover_after", u16, estimator.compass_health.recover_after),
      F("health.compass", "stuck_after", u16, estimator.compass_health.stuck_after),
      F("health.gps", "fail_after_gated", u16, estimator.gps_health.fail_after_gated),
      F("health.gps", "recover_after", u16, estimator.gps_health.recover_after),
      F("health.gps", "stuck_after", u16, estimator.gps_health.stuck_after),
      F("imu", "rotation", mat3, frames.imu_rotation),
      F("magnetometer", "rotation", mat3, frames.magnetometer_rotation),
      F("magnetometer", "hard_iron", vec3, frames.hard_iron),
      F("magnetometer", "soft_iron", mat3, frames.soft_iron),
  };
  return f;
}
#undef F

// Bitwise equality of one field in two Settings.
bool same(const Field& f, const Settings& a, const Settings& b);
// Every field of a and b equal (bitwise); on failure, the first that differs in *which.
bool all_same(const Settings& a, const Settings& b, std::string* which = nullptr);

// Members of an aggregate: the most initialisers T{...} accepts (each converts to anything).
struct Anything {
  template <typename T>
  operator T() const;  // declared only: used in unevaluated contexts
};
// Probing T{a, b} with fewer initialisers than members is the point: no warning for it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
template <typename T, typename... A>
constexpr auto brace_init(int) -> decltype(T{std::declval<A>()...}, true) {
  return true;
}
template <typename T, typename... A>
constexpr bool brace_init(...) {
  return false;
}
#pragma GCC diagnostic pop
template <typename T, std::size_t... I>
constexpr bool init_with(std::index_sequence<I...>) {
  return brace_init<T, decltype((void)I, Anything{})...>(0);
}
template <typename T, std::size_t N = 0>
constexpr std::size_t member_count() {
  if constexpr (init_with<T>(std::make_index_sequence<N + 1>{})) return member_count<T, N + 1>();
  else return N;
}

}  // namespace settings_test

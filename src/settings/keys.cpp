#include "settings/keys.hpp"

#include <cstring>

#include "heliest/common/constants.hpp"

namespace heliest::settings {
namespace {

// Where a key lives in Settings: a captureless lambda returning a reference to the member.
#define HELIEST_REF(Type, path) Type([](Settings& s) -> auto& { return s.path; })
#define REAL(path) HELIEST_REF(RealRef, path)
#define TIME(path) HELIEST_REF(TimeRef, path)
#define U16(path) HELIEST_REF(U16Ref, path)
#define U32(path) HELIEST_REF(U32Ref, path)
#define BOOL(path) HELIEST_REF(BoolRef, path)
#define VEC3(path) HELIEST_REF(Vec3Ref, path)
#define MAT3(path) HELIEST_REF(Mat3Ref, path)
#define STRING(path) HELIEST_REF(StringRef, path)
#define FILTER(path) HELIEST_REF(FilterRef, path)

constexpr const char* kGate = "NIS threshold; <= 0 accepts every sample; not NaN";
constexpr const char* kRotation =
    "orthonormal (max |R^T R - I| <= [translation] orthonormal_tolerance), det +1; rows of 3 numbers";

std::vector<Key> make_keys() {
  const double d = deg;
  std::vector<Key> k = {
      // ---- [attitude]: AttitudeFilterConfig (checked by AttitudeFilter::validate)
      {"attitude", "sigma_r", Part::attitude, REAL(estimator.attitude.sigma_r), "rad/s/sqrt(Hz)", "> 0, finite",
       "gyro rate white noise (angle random walk), the paper's sigma_r", d, "deg/s/sqrt(Hz)"},
      {"attitude", "sigma_w", Part::attitude, REAL(estimator.attitude.sigma_w), "rad/s/sqrt(s)", ">= 0, finite",
       "gyro bias rate random walk, the paper's sigma_w", d, "deg/s/sqrt(s)"},
      {"attitude", "sigma_gyro_scale", Part::attitude, REAL(estimator.attitude.sigma_gyro_scale), "1", ">= 0, finite",
       "gyro scale-factor error (1 sigma fraction): attitude noise growing with the angle turned; 0: none"},
      {"attitude", "sigma_inclinometer", Part::attitude, REAL(estimator.attitude.sigma_inclinometer), "rad",
       "> 0, finite", "inclinometer noise per sample, each of roll and pitch", d, "deg"},
      {"attitude", "sigma_compass", Part::attitude, REAL(estimator.attitude.sigma_compass), "rad", "> 0, finite",
       "compass (yaw) noise per sample", d, "deg"},
      {"attitude", "sigma_attitude", Part::attitude, REAL(estimator.attitude.sigma_attitude), "rad", "> 0, finite",
       "noise per axis of a whole-attitude measurement", d, "deg"},
      {"attitude", "gate_inclinometer", Part::attitude, REAL(estimator.attitude.gate_inclinometer), "1", kGate,
       "chi-square gate on the inclinometers' NIS (2 dof; default 99.9 %)"},
      {"attitude", "gate_compass", Part::attitude, REAL(estimator.attitude.gate_compass), "1", kGate,
       "chi-square gate on the compass NIS (1 dof; default 99.9 %)"},
      {"attitude", "gate_attitude", Part::attitude, REAL(estimator.attitude.gate_attitude), "1", kGate,
       "chi-square gate on a whole-attitude NIS (3 dof; default 99.9 %)"},
      {"attitude", "sigma_gravity", Part::attitude, REAL(estimator.attitude.sigma_gravity), "rad", "> 0, finite",
       "direction noise of one specific-force sample (the accelerometer as a gravity direction)", d, "deg"},
      {"attitude", "sigma_field", Part::attitude, REAL(estimator.attitude.sigma_field), "rad", "> 0, finite",
       "direction noise of one magnetic-field sample (field direction and field heading updates)", d, "deg"},
      {"attitude", "sigma_zero_rate", Part::attitude, REAL(estimator.attitude.sigma_zero_rate), "rad/s",
       "> 0, finite", "noise per axis of the mean gyro rate over a rest window (zero-rate update)", d, "deg/s"},
      {"attitude", "gate_gravity", Part::attitude, REAL(estimator.attitude.gate_gravity), "1", kGate,
       "chi-square gate on the gravity direction's NIS (2 dof; default 99.9 %)"},
      {"attitude", "gate_field", Part::attitude, REAL(estimator.attitude.gate_field), "1", kGate,
       "chi-square gate on the field direction's NIS (2 dof; default 99.9 %)"},
      {"attitude", "gate_field_heading", Part::attitude, REAL(estimator.attitude.gate_field_heading), "1", kGate,
       "chi-square gate on the field heading's NIS (1 dof; default 99.9 %)"},
      {"attitude", "gate_zero_rate", Part::attitude, REAL(estimator.attitude.gate_zero_rate), "1", kGate,
       "chi-square gate on the zero-rate update's NIS (3 dof; default 99.9 %)"},
      {"attitude", "min_specific_force", Part::attitude, REAL(estimator.attitude.min_specific_force), "m/s^2",
       "> 0, finite", "a specific force (measured or predicted) shorter than this has no direction (free fall)", g0,
       "g"},
      {"attitude", "min_field_ratio", Part::attitude, REAL(estimator.attitude.min_field_ratio), "1", "> 0, < 1",
       "a measured field shorter than this fraction of the reference field has no direction"},
      {"attitude", "euler_singularity_margin", Part::attitude, REAL(estimator.attitude.euler_singularity_margin), "rad",
       "> 0, < pi/2", "inclinometer and compass updates refused within this angle of pitch +-90 deg", d, "deg"},
      {"attitude", "initial_sigma_attitude", Part::attitude, REAL(estimator.attitude.initial_sigma_attitude), "rad",
       "> 0, finite", "initial attitude error sigma per axis, at alignment", d, "deg"},
      {"attitude", "initial_sigma_bias", Part::attitude, REAL(estimator.attitude.initial_sigma_bias), "rad/s",
       "> 0, finite", "initial gyro bias sigma per axis", d, "deg/s"},
      {"attitude", "max_rate_norm", Part::attitude, REAL(estimator.attitude.max_rate_norm), "rad/s",
       "> 0, finite, >= [estimator] gyro_range_per_axis",
       "sanity limit on |omega| of one IMU sample (absurd input); not the per-axis range", d, "deg/s"},
      {"attitude", "min_dt", Part::attitude, REAL(estimator.attitude.min_dt), "s", "> 0, < max_dt",
       "shortest IMU interval the attitude filter accepts"},
      {"attitude", "max_dt", Part::attitude, REAL(estimator.attitude.max_dt), "s", "> min_dt, finite",
       "longest IMU interval the attitude filter accepts (longer: a gap)"},
      {"attitude", "unit_tolerance", Part::attitude, REAL(estimator.attitude.unit_tolerance), "1", "> 0, finite",
       "allowed | |q| - 1 | of a quaternion handed in"},

      // ---- [translation]: TranslationFilterConfig (checked by TranslationFilter::set_config)
      {"translation", "sigma_q", Part::translation, REAL(estimator.translation.sigma_q), "m/s/sqrt(s)",
       "> 0, finite", "accelerometer velocity random walk, the paper's sigma_q (white acceleration noise)"},
      {"translation", "sigma_gps", Part::translation, REAL(estimator.translation.sigma_gps), "m", "> 0, finite",
       "GPS position noise per NED axis (the fallback when a fix carries no accuracy)"},
      {"translation", "gravity", Part::translation, REAL(estimator.translation.gravity), "m/s^2", "finite",
       "gravity in the navigation frame, down positive"},
      {"translation", "gate_gps", Part::translation, REAL(estimator.translation.gate_gps), "1",
       "NIS threshold; <= 0 accepts every fix; finite", "chi-square gate on the GPS NIS (3 dof; default 99.9 %)"},
      {"translation", "gate_gps_with_velocity", Part::translation, REAL(estimator.translation.gate_gps_with_velocity),
       "1", "NIS threshold; <= 0 accepts every fix; finite",
       "chi-square gate on the NIS of a fix with velocity (6 dof; default 99.9 %)"},
      {"translation", "initial_sigma_position", Part::translation,
       REAL(estimator.translation.initial_sigma_position), "m", "> 0, finite",
       "initial position error sigma per axis, at the first fix"},
      {"translation", "initial_sigma_velocity", Part::translation,
       REAL(estimator.translation.initial_sigma_velocity), "m/s", "> 0, finite",
       "initial velocity error sigma per axis"},
      {"translation", "fixed_gain", Part::translation, BOOL(estimator.translation.fixed_gain), "", "true or false",
       "fixed-gain mode: no covariance propagation, every fix fused with the steady-state gain"},
      {"translation", "gps_period", Part::translation, REAL(estimator.translation.gps_period), "s",
       "> 0, finite, equal to [estimator] gps_period_us (within 1 us)",
       "nominal interval between fixes, for the steady-state gain"},
      {"translation", "min_dt", Part::translation, REAL(estimator.translation.min_dt), "s", "> 0, < max_dt",
       "shortest IMU interval the translational filter accepts"},
      {"translation", "max_dt", Part::translation, REAL(estimator.translation.max_dt), "s", "> min_dt, finite",
       "longest IMU interval the translational filter accepts (longer: a gap)"},
      {"translation", "max_specific_force", Part::translation, REAL(estimator.translation.max_specific_force),
       "m/s^2", "> 0, finite, >= [estimator] accelerometer_range_per_axis",
       "sanity limit on |specific force| of one sample (absurd input)", g0, "g"},
      {"translation", "orthonormal_tolerance", Part::translation,
       REAL(estimator.translation.orthonormal_tolerance), "1", "> 0, finite",
       "allowed max |C^T C - I| of a rotation handed in (also the check of the rotations here)"},

      // ---- [estimator]: EstimatorConfig (checked by heliest::validate(EstimatorConfig))
      {"estimator", "imu_period_us", Part::estimator, TIME(estimator.imu_period_us), "us", "> 0",
       "nominal IMU interval (a sample's dt of 0 means this)"},
      {"estimator", "attitude_sensor_period_us", Part::estimator, TIME(estimator.attitude_sensor_period_us), "us",
       "> 0", "nominal compass / inclinometer interval"},
      {"estimator", "gps_period_us", Part::estimator, TIME(estimator.gps_period_us), "us",
       "> 0, equal to [translation] gps_period", "nominal GPS interval"},
      {"estimator", "max_latency_us", Part::estimator, TIME(estimator.max_latency_us), "us", ">= 0",
       "how late an aiding sample may arrive and still be fused"},
      {"estimator", "max_imu_gap_us", Part::estimator, TIME(estimator.max_imu_gap_us), "us", "> 0",
       "a longer IMU gap re-initialises the estimator"},
      {"estimator", "timeout_periods", Part::estimator, U32(estimator.timeout_periods), "1", "1 .. 4294967295",
       "a sensor silent for this many nominal periods is reported timed out"},
      {"estimator", "gyro_range_per_axis", Part::estimator, REAL(estimator.gyro_range_per_axis), "rad/s",
       "> 0, finite", "gyro full scale per axis: a sample at or beyond it is saturated, rejected and bridged", d,
       "deg/s"},
      {"estimator", "accelerometer_range_per_axis", Part::estimator, REAL(estimator.accelerometer_range_per_axis),
       "m/s^2", "> 0, finite", "accelerometer full scale per axis (saturation, as the gyro range)", g0, "g"},
      {"estimator", "attitude_nis_limit", Part::estimator, REAL(estimator.attitude_nis_limit), "1",
       "not NaN; <= 0: monitor off",
       "divergence monitor: moving-average NIS per dof above which the attitude covariance is re-opened"},
      {"estimator", "attitude_nis_window", Part::estimator, U16(estimator.attitude_nis_window), "1", "0 .. 64",
       "divergence monitor: fused samples in the moving average"},
      {"estimator", "check_integrity", Part::estimator, BOOL(estimator.check_integrity), "", "true or false",
       "after every step check the quaternion norm and the covariances, and repair what fails"},
      {"estimator", "integrity_full_check_steps", Part::estimator, U32(estimator.integrity_full_check_steps), "1",
       "1 .. 4294967295",
       "the integrity check's Cholesky factor: after a step that fused a measurement and every this many steps "
       "(the other steps: every entry finite, every variance positive)"},
      {"estimator", "magnetic_declination", Part::estimator, REAL(estimator.magnetic_declination), "rad",
       "-pi .. pi", "magnetic declination, east positive: true heading = magnetic heading + declination", d,
       "deg"},
      {"estimator", "magnetic_reference_ned", Part::estimator, VEC3(estimator.magnetic_reference_ned), "gauss",
       "3 finite numbers; [0, 0, 0]: unknown",
       "the Earth's field at the site, north-east-down, in the magnetometer's unit; heliest-run sets it with "
       "magnetic_model"},
      {"estimator", "magnetic_model", Part::magnetic, STRING(magnetic.magnetic_model), "", "\"none\" or \"wmm2025\"",
       "heliest-run: \"wmm2025\" sets magnetic_declination and magnetic_reference_ned from the World Magnetic "
       "Model at --origin or the first GPS fix, on magnetic_date; \"none\": they are the settings' own"},
      {"estimator", "magnetic_date", Part::magnetic, REAL(magnetic.magnetic_date), "year",
       "0 (not set) or a decimal year 1900 .. 2100 (the model takes its own span)",
       "decimal year at which magnetic_model is evaluated (heliest-run --date overrides it)"},
      {"estimator", "tilt_from_imu", Part::estimator, BOOL(estimator.tilt_from_imu), "", "true or false",
       "take the tilt from the IMU samples' own specific force, averaged over attitude_sensor_period_us"},
      {"estimator", "sigma_accelerometer_tilt", Part::estimator, REAL(estimator.sigma_accelerometer_tilt), "rad",
       ">= 0, finite", "direction noise of one averaged accelerometer sample; 0: [attitude] sigma_gravity"},
      {"estimator", "sigma_magnetometer_heading", Part::estimator, REAL(estimator.sigma_magnetometer_heading), "rad",
       ">= 0, finite", "direction noise of one magnetometer sample (its heading's over cos(dip)); 0: [attitude] sigma_field"},
      {"estimator", "accelerometer_disturbance_gain", Part::estimator, REAL(estimator.accelerometer_disturbance_gain),
       "1", ">= 0, finite", "the accelerometer's sigma grows by this times the unpredicted specific force / g"},
      {"estimator", "field_strength_gain", Part::estimator, REAL(estimator.field_strength_gain), "rad", ">= 0, finite",
       "the magnetometer's sigma grows by this times the field's strength departure (fraction of the reference)"},
      {"estimator", "field_dip_gain", Part::estimator, REAL(estimator.field_dip_gain), "1", ">= 0, finite",
       "the magnetometer's sigma grows by this times the field's dip departure from the reference"},
      {"estimator", "disturbance_hold_us", Part::estimator, TIME(estimator.disturbance_hold_us), "us", ">= 0; 0: none",
       "a vector sample's disturbance is held as a peak decaying with this time constant (weights the next ones down)"},
      {"estimator", "tilt_lowpass_us", Part::estimator, TIME(estimator.tilt_lowpass_us), "us", ">= 0; 0: none",
       "each tilt window is low-passed (two first-order stages of this time constant) in the gyros' own frame"},
      {"estimator", "rest_detection", Part::estimator, BOOL(estimator.rest_detection), "", "true or false",
       "while the gyro and specific force are quiet, the mean gyro rate observes the bias ([attitude] sigma_zero_rate)"},
      {"estimator", "rest_max_rate", Part::estimator, REAL(estimator.rest.max_rate), "rad/s", "> 0, finite",
       "at rest: the measured rate's norm at most this (above the gyro's bias and noise)", d, "deg/s"},
      {"estimator", "rest_max_specific_force_deviation", Part::estimator, REAL(estimator.rest.max_specific_force_deviation),
       "m/s^2", "> 0, finite", "at rest: the specific force within this of its own low-pass"},
      {"estimator", "rest_min_duration", Part::estimator, REAL(estimator.rest.min_duration), "s", "> 0, finite",
       "both quiet this long: at rest; each such window's mean rate is one zero-rate update"},
      {"estimator", "rest_lowpass_time_constant", Part::estimator, REAL(estimator.rest.lowpass_time_constant), "s",
       "> 0, finite", "time constant of the specific force's low-pass in the rest test"},
      {"estimator", "heading_wait_us", Part::estimator, TIME(estimator.heading_wait_us), "us",
       "any; < 0: wait for a heading",
       "with a tilt but no heading sample for this long, align the tilt alone (heading unobserved until one comes)"},
      {"estimator", "recovery_after_us", Part::estimator, TIME(estimator.recovery_after_us), "us", ">= 0; 0: never",
       "re-align the attitude when consistent accelerometer or magnetometer samples disagree with it this long"},
      {"estimator", "recovery_min_samples", Part::estimator, U16(estimator.recovery_min_samples), "1", "0 .. 65535",
       "consistent disagreeing samples the recovery needs besides the time"},
      {"estimator", "recovery_gravity_tolerance", Part::estimator, REAL(estimator.recovery_gravity_tolerance), "m/s^2",
       "> 0, finite", "an accelerometer sample reads gravity alone when its norm is this close to g0", g0, "g"},
      {"estimator", "recovery_field_tolerance", Part::estimator, REAL(estimator.recovery_field_tolerance), "1",
       "> 0, finite", "a field sample is consistent when its strength is this close to the reference's (fraction)"},
      {"estimator", "recovery_dip_tolerance", Part::estimator, REAL(estimator.recovery_dip_tolerance), "rad",
       "> 0, finite", "and its dip against the accelerometer's vertical this close to the reference dip", d, "deg"},
      {"estimator", "filter", Part::estimator, FILTER(estimator.filter), "", "\"decoupled\" or \"coupled\"",
       "the paper's decoupled attitude and translational filters, or one coupled GPS-aided inertial filter ([coupled])"},
      // ---- [coupled]: CoupledSettings, the coupled filter's own (the rest it shares with the two filters)
      {"coupled", "sigma_accel_bias", Part::estimator, REAL(estimator.coupled.sigma_accel_bias), "m/s^2/sqrt(s)",
       ">= 0, finite", "accelerometer bias random walk; 0 holds the bias constant"},
      {"coupled", "initial_sigma_accel_bias", Part::estimator, REAL(estimator.coupled.initial_sigma_accel_bias), "m/s^2",
       "> 0, finite", "the accelerometer bias's sigma per axis at the start"},
      {"coupled", "lever_arm", Part::estimator, VEC3(estimator.coupled.lever_arm), "m", "3 finite numbers",
       "the GPS antenna in body axes from the IMU"},
      {"coupled", "latitude", Part::estimator, REAL(estimator.coupled.nav.latitude), "rad", "-pi/2 .. pi/2",
       "geodetic latitude of the navigation frame's origin (gravity, the Earth's rate)", d, "deg"},
      {"coupled", "height", Part::estimator, REAL(estimator.coupled.nav.height), "m", "finite",
       "ellipsoidal height of the origin"},
      {"coupled", "earth_rotation", Part::estimator, BOOL(estimator.coupled.nav.earth_rotation), "", "true or false",
       "the Earth turns (15 deg/h, Coriolis); false: a non-rotating Earth"},
      {"coupled", "flat_gravity", Part::estimator, REAL(estimator.coupled.nav.flat_gravity), "m/s^2",
       ">= 0, finite; 0: WGS-84 normal gravity", "> 0: a flat Earth with this gravity straight down (a simulator's world)"},
      {"coupled", "tilt_aid", Part::estimator, BOOL(estimator.coupled.tilt_aid), "", "true or false",
       "fuse the tilt sensor (inclinometers or accelerometer windows) as an aid; off: counted unused"},
      {"coupled", "align_in_flight", Part::estimator, BOOL(estimator.coupled.align_in_flight), "", "true or false",
       "with GPS velocity, the start waits for a second fix and takes its tilt from the velocity change when the tilt sensor's disagrees (a manoeuvre)"},
      {"coupled", "alignment_span_us", Part::estimator, TIME(estimator.coupled.alignment_span_us), "us", "> 0",
       "the least time between the two fixes of the alignment in flight (at most three times it)"},
  };
  // ---- [health.*]: SensorHealthConfig per aiding sensor (checked by validate(EstimatorConfig))
  struct Health {
    const char* table;
    U16Ref fail, recover, stuck;
  };
  const Health health[] = {
      {"health.inclinometer", U16(estimator.inclinometer_health.fail_after_gated),
       U16(estimator.inclinometer_health.recover_after), U16(estimator.inclinometer_health.stuck_after)},
      {"health.compass", U16(estimator.compass_health.fail_after_gated), U16(estimator.compass_health.recover_after),
       U16(estimator.compass_health.stuck_after)},
      {"health.gps", U16(estimator.gps_health.fail_after_gated), U16(estimator.gps_health.recover_after),
       U16(estimator.gps_health.stuck_after)},
  };
  for (const Health& h : health) {
    k.push_back({h.table, "fail_after_gated", Part::estimator, h.fail, "1", "0 .. 65535; 0: never",
                 "marked failed after this many consecutive samples rejected by the gate"});
    k.push_back({h.table, "recover_after", Part::estimator, h.recover, "1", "1 .. 65535",
                 "a failed sensor is trusted again after this many consecutive consistent samples"});
    k.push_back({h.table, "stuck_after", Part::estimator, h.stuck, "1", "0 .. 65535; 0: no stuck detector",
                 "marked stuck after this many consecutive samples equal to the previous one"});
  }
  // ---- [imu], [magnetometer]: io::SensorFrames (checked here; used by the raw inputs)
  k.push_back({"imu", "rotation", Part::frames, MAT3(frames.imu_rotation), "1", kRotation,
               "IMU sensor-to-body rotation R (v_body = R v_sensor), rows"});
  k.push_back({"magnetometer", "rotation", Part::frames, MAT3(frames.magnetometer_rotation), "1", kRotation,
               "magnetometer sensor-to-body rotation, rows"});
  k.push_back({"magnetometer", "hard_iron", Part::frames, VEC3(frames.hard_iron), "gauss", "3 finite numbers",
               "hard-iron offset, sensor axes, subtracted from the reading"});
  k.push_back({"magnetometer", "soft_iron", Part::frames, MAT3(frames.soft_iron), "1",
               "finite, determinant > 0; rows of 3 numbers",
               "soft-iron correction matrix S: corrected = S (reading - hard_iron)"});
  return k;
}

#undef HELIEST_REF
#undef REAL
#undef TIME
#undef U16
#undef U32
#undef BOOL
#undef VEC3
#undef MAT3
#undef STRING
#undef FILTER

}  // namespace

const std::vector<Key>& keys() {
  static const std::vector<Key> k = make_keys();
  return k;
}

std::vector<const char*> tables() {
  std::vector<const char*> t;
  for (const Key& k : keys()) {
    bool seen = false;
    for (const char* s : t) seen = seen || std::strcmp(s, k.table) == 0;
    if (!seen) t.push_back(k.table);
  }
  return t;
}

std::string key_label(const Key& k) { return std::string("[") + k.table + "] " + k.name; }

}  // namespace heliest::settings

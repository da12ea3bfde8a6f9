#pragma once
// Status codes: every filter operation reports one instead of throwing.

#include <cstdint>

namespace heliest {

enum class Status : std::uint8_t {
  ok = 0,
  rejected_by_gate,     ///< innovation failed the chi-square gate; state unchanged
  non_finite_input,     ///< NaN or Inf in an input; state unchanged
  bad_dt,               ///< sample interval <= 0, or above the configured maximum
  rate_out_of_range,    ///< |omega| above the configured gyro range (saturated or absurd)
  not_unit_quaternion,  ///< quaternion norm too far from 1 to be an attitude
  bad_noise,            ///< a noise sigma or a limit of the configuration not finite and positive
  singular_innovation,  ///< innovation covariance S not positive definite
  not_initialised,      ///< the filter has no state yet
  stale_sample,         ///< time tag older than the filter can still use
  out_of_order,         ///< time tag not after the previous sample of the same sensor
  covariance_repaired,  ///< P had lost symmetry or definiteness and was repaired
  not_rotation_matrix,  ///< a rotation handed in is not orthonormal with determinant +1
  specific_force_out_of_range,  ///< |specific force| above the configured accelerometer range
  bad_covariance,       ///< a covariance handed in (an initial P) is not symmetric positive definite
  no_steady_state,      ///< the steady-state Riccati equation (DARE) has no finite solution
  isolated,             ///< the sensor is failed: the sample was tested against the gate, not fused
  stuck,                ///< the sensor repeats one value: the sample was not fused
  bad_time,             ///< time tag outside +-2^62 us (differences of such times would overflow)
  degenerate_vector,    ///< a sensor vector is zero, or points where its angles are undefined
  euler_singular,       ///< the attitude is within the configured angle of pitch +-90 deg, where roll and
                        ///< yaw are one rotation: an Euler-angle measurement cannot be used; state unchanged
  not_used,             ///< the configured mode does not fuse this sensor (the tilt sensor in the coupled mode
                        ///< without its aid): counted, state unchanged
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::rejected_by_gate: return "rejected by the chi-square gate";
    case Status::non_finite_input: return "input is NaN or Inf";
    case Status::bad_dt: return "sample interval not positive or too long";
    case Status::rate_out_of_range: return "angular rate outside the gyro range";
    case Status::not_unit_quaternion: return "quaternion is not of unit norm";
    case Status::bad_noise: return "noise sigma or configured limit not finite and positive";
    case Status::singular_innovation: return "innovation covariance not positive definite";
    case Status::not_initialised: return "filter not initialised";
    case Status::stale_sample: return "sample too old to fuse";
    case Status::out_of_order: return "sample out of order or duplicated";
    case Status::covariance_repaired: return "covariance repaired";
    case Status::not_rotation_matrix: return "rotation matrix not orthonormal";
    case Status::specific_force_out_of_range: return "specific force outside the accelerometer range";
    case Status::bad_covariance: return "covariance not symmetric positive definite";
    case Status::no_steady_state: return "no steady-state (DARE) solution";
    case Status::isolated: return "sensor isolated: tested, not fused";
    case Status::stuck: return "sensor stuck on one value: not fused";
    case Status::bad_time: return "time tag out of range";
    case Status::degenerate_vector: return "sensor vector zero or in a direction without defined angles";
    case Status::euler_singular: return "attitude too near pitch +-90 deg for an Euler-angle measurement";
    case Status::not_used: return "the configured mode does not fuse this sensor";
  }
  return "unknown status";
}

}  // namespace heliest

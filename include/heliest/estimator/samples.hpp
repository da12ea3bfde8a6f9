#pragma once
// Sensor samples handed to the Estimator, each with the time of validity its source tagged it with.
// Times are heliest::TimeUs (signed 64-bit integer microseconds) on one clock (the sensor unit's,
// e.g. the C-MIGITS time tag), so that ordering and latency are exact.

#include <cstdint>

#include "heliest/common/time.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// Inertial sample. By default C-MIGITS-style increments over (time_us - dt, time_us]; with
/// `rates` set, the two vectors are instead the body rate (rad/s) and specific force (m/s^2)
/// measured at time_us.
template <typename Scalar>
struct ImuSample {
  TimeUs time_us = 0;
  Scalar dt = Scalar(0);  ///< s, the integration interval; 0 means the configured IMU period
  Vector3<Scalar> delta_theta = Vector3<Scalar>::Zero();     ///< rad, body axes (or rad/s)
  Vector3<Scalar> delta_velocity = Vector3<Scalar>::Zero();  ///< m/s, body axes (or m/s^2)
  bool rates = false;
};

/// Two-axis inclinometer: roll phi and pitch theta, rad.
template <typename Scalar>
struct InclinometerSample {
  TimeUs time_us = 0;
  Scalar roll = Scalar(0);
  Scalar pitch = Scalar(0);
};

/// Compass: yaw psi (heading, clockwise from north), rad.
template <typename Scalar>
struct CompassSample {
  TimeUs time_us = 0;
  Scalar yaw = Scalar(0);
};

/// GPS position fix in the local north-east-down frame (m) about the estimator's origin; see
/// heliest::io::LocalFrame (src/can/local_frame.hpp, GeographicLib) to convert latitude, longitude
/// and altitude.
template <typename Scalar>
struct GpsSample {
  TimeUs time_us = 0;  ///< time of validity of the fix (it usually arrives later)
  Vector3<Scalar> position = Vector3<Scalar>::Zero();
  Scalar sigma = Scalar(0);  ///< m per axis; 0 means the configured sigma
};

}  // namespace heliest

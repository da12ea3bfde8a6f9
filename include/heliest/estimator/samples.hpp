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

/// Accelerometer: specific force (m/s^2) in body axes (front-right-down), the sensor's axes already
/// rotated into the body's. At rest it is -g in body axes: the tilt sensor of a real IMU.
template <typename Scalar>
struct AccelerometerSample {
  TimeUs time_us = 0;
  Vector3<Scalar> specific_force = Vector3<Scalar>::Zero();
};

/// Magnetometer: the magnetic field in body axes, calibrated (hard and soft iron removed) and
/// rotated into the body's axes; any unit (its direction is what is used).
template <typename Scalar>
struct MagnetometerSample {
  TimeUs time_us = 0;
  Vector3<Scalar> field = Vector3<Scalar>::Zero();
};

/// GPS fix in the local north-east-down frame (m) about the estimator's origin; see
/// heliest::io::LocalFrame (src/can/local_frame.hpp, GeographicLib) to convert latitude, longitude
/// and altitude. The receiver's own 1-sigma accuracies, where it reports them, are the measurement
/// noise; 0 means the configured sigma.
template <typename Scalar>
struct GpsSample {
  TimeUs time_us = 0;  ///< time of validity of the fix (it usually arrives later)
  Vector3<Scalar> position = Vector3<Scalar>::Zero();
  Scalar sigma = Scalar(0);       ///< m, north and east (horizontal accuracy per axis); 0: configured
  Scalar sigma_down = Scalar(0);  ///< m, down (vertical accuracy); 0: the same as sigma
  /// NED velocity (m/s) with its 1-sigma accuracy per axis; velocity_sigma 0: no velocity in the fix.
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();
  Scalar velocity_sigma = Scalar(0);
};

}  // namespace heliest

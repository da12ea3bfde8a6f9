#pragma once
// The raw inputs' conversion, message -> sample, in one place: the IMU's and the magnetometer's
// sensor-to-body rotations and the magnetometer's hard- and soft-iron calibration
// (settings' [imu] and [magnetometer], io::SensorFrames) are applied here and nowhere else.
//
//   IMU increments, IMU rates, accelerometer:  v_body = R_imu v_sensor
//   magnetometer:                              m_body = R_mag * soft_iron * (m_sensor - hard_iron)
//
// The declination is not applied here: a magnetometer sample stays magnetic (the library's heading
// conversion takes the declination from its own settings).
#include <cstddef>

#include <Eigen/Core>

#include "heliest/can/messages.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/samples.hpp"
#include "heliest/estimator/estimator.hpp"
#include "settings/sensor_frames.hpp"

namespace heliest::io {

// Whether an estimator type takes the raw vectors (Estimator::push(AccelerometerSample) and
// push(MagnetometerSample)): the library's Estimator does; a test double that does not leaves it
// false, and the boundary then converts and counts such samples without pushing them.
template <class Est>
inline constexpr bool kEstimatorTakesRawSamples = false;
template <class Scalar, std::size_t ImuCapacity, std::size_t AidingCapacity, std::size_t HistoryLength>
inline constexpr bool kEstimatorTakesRawSamples<Estimator<Scalar, ImuCapacity, AidingCapacity, HistoryLength>> = true;

// A magnetometer field below this (gauss) after calibration is no field: the Earth's is 0.25-0.65
// gauss, so a reading this small is a dead or unconnected sensor, or a calibration that cancels it.
inline constexpr double kMinMagneticField = 1e-3;

namespace raw {

inline Eigen::Vector3d vec(const double* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

template <class Scalar>
Vector3<Scalar> cast(const Eigen::Vector3d& v) {
  return v.cast<Scalar>();
}

template <class Scalar>
ImuSample<Scalar> imu_increment(const can::ImuIncrement& m, TimeUs t, Scalar dt, const SensorFrames& f) {
  ImuSample<Scalar> s;
  s.time_us = t;
  s.dt = dt;
  s.delta_theta = cast<Scalar>(f.imu_rotation * vec(m.delta_theta));
  s.delta_velocity = cast<Scalar>(f.imu_rotation * vec(m.delta_velocity));
  return s;
}

// Rates at an instant: dt 0, the library takes the interval from consecutive time stamps.
template <class Scalar>
ImuSample<Scalar> imu_rate(const can::ImuRate& m, TimeUs t, const SensorFrames& f) {
  ImuSample<Scalar> s;
  s.time_us = t;
  s.dt = Scalar(0);
  s.rates = true;
  s.delta_theta = cast<Scalar>(f.imu_rotation * vec(m.rate));
  s.delta_velocity = cast<Scalar>(f.imu_rotation * vec(m.specific_force));
  return s;
}

template <class Scalar>
AccelerometerSample<Scalar> accelerometer(const can::AccelerometerVector& m, TimeUs t, const SensorFrames& f) {
  AccelerometerSample<Scalar> s;
  s.time_us = t;
  s.specific_force = cast<Scalar>(f.imu_rotation * vec(m.specific_force));
  return s;
}

// False (s untouched) when the calibrated field is weaker than kMinMagneticField or not finite.
template <class Scalar>
bool magnetometer(const can::MagnetometerVector& m, TimeUs t, const SensorFrames& f, MagnetometerSample<Scalar>& s) {
  const Eigen::Vector3d body = f.magnetometer_rotation * (f.soft_iron * (vec(m.field) - f.hard_iron));
  const double n = body.norm();
  if (!(n >= kMinMagneticField) || !body.allFinite()) return false;
  s.time_us = t;
  s.field = cast<Scalar>(body);
  return true;
}

}  // namespace raw
}  // namespace heliest::io

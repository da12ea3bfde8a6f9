#pragma once
// heliest::Estimator, the raw vector sensors (included by estimator.hpp, which declares the class).
//
// Accelerometer: the tilt sensor, in the inclinometers' place (their slot, health machine, gate and
// update, with EstimatorConfig::sigma_accelerometer_tilt). Each sample is checked (time, order,
// NaN, zero, an axis at or beyond accelerometer_range_per_axis: counted invalid), then averaged over
// attitude_sensor_period_us (vector_average.hpp); each completed window's mean becomes roll and pitch
// (attitude/vector_sensors.hpp) at the window's mean time, fused against the attitude of that time.
// With tilt_from_imu the IMU samples' own specific force feeds the same average instead.
//
// Magnetometer: the heading sensor, in the compass's place. Tilt compensation uses the roll and
// pitch of the filter's attitude at the sample's time (the step history; while aligning, the tilt
// the alignment has), not a second sensor's reading; the declination is added. All of it runs in
// step(), on the loop's thread.

#include "heliest/attitude/vector_sensors.hpp"
#include "heliest/estimator/estimator.hpp"

namespace heliest {

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::take_accelerometer(const AccelerometerSample<Scalar>& s) {
  SensorStatus& st = status(Sensor::inclinometer);
  if (config_.tilt_from_imu) return count(st, Status::not_initialised, st.unused);  // the IMU is the tilt sensor
  if (!time_in_range(s.time_us)) return count(st, Status::bad_time, st.invalid);
  if (have_accelerometer_ && s.time_us <= last_accelerometer_us_) return count(st, Status::out_of_order, st.out_of_order);
  const Vec3& f = s.specific_force;
  if (!is_finite(f)) return count(st, Status::non_finite_input, st.invalid);
  if (!(f.cwiseAbs().maxCoeff() < config_.accelerometer_range_per_axis))
    return count(st, Status::specific_force_out_of_range, st.invalid);
  if (!(f.cwiseAbs().maxCoeff() > Scalar(0))) return count(st, Status::degenerate_vector, st.invalid);
  have_accelerometer_ = true, last_accelerometer_us_ = s.time_us;
  ++st.averaged;
  if (tilt_average_.add(s.time_us, s.time_us, f, Scalar(1), config_.attitude_sensor_period_us))
    fuse_tilt(tilt_average_.done());
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::take_imu_tilt(const ImuSample<Scalar>& s, Scalar dt) {
  // Increments: the mean specific force over (t - dt, t], valid at the interval's middle; rates: at t.
  const TimeUs t = s.rates ? s.time_us : s.time_us - TimeUs(std::llround(double(dt) * 5e5));
  const Vec3 weighted = s.rates ? Vec3(s.delta_velocity * dt) : s.delta_velocity;
  if (!tilt_average_.add(s.time_us, t, weighted, dt, config_.attitude_sensor_period_us)) return;
  inputs_.note_derived(Sensor::inclinometer);
  ++status(Sensor::inclinometer).averaged;  // fuse_tilt moves the window's one count to its outcome
  fuse_tilt(tilt_average_.done());
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_tilt(const typename VectorAverage<Scalar>::Window& w) {
  SensorStatus& st = status(Sensor::inclinometer);
  --st.averaged;  // the window's last sample: its outcome is counted below
  if (!admissible(Sensor::inclinometer, w.time_us, is_finite(w.mean))) return;
  Tilt<Scalar> tilt;
  if (const Status cs = tilt_from_specific_force(w.mean, tilt); cs != Status::ok) return count(st, cs, st.invalid);
  const Scalar sigma = config_.sigma_accelerometer_tilt;
  apply_attitude_sensor(
      Sensor::inclinometer, w.time_us, Vec3(tilt.roll, tilt.pitch, Scalar(0)),
      [&] { alignment_.inclinometers(tilt.roll, tilt.pitch); },
      [&](auto& f, const Quat& q) { return f.update_inclinometers_at(q, tilt.roll, tilt.pitch, sigma); });
}

template <typename Scalar, std::size_t I, std::size_t A, std::size_t H>
void Estimator<Scalar, I, A, H>::fuse_magnetometer(const MagnetometerSample<Scalar>& s) {
  SensorStatus& st = status(Sensor::compass);
  if (!admissible(Sensor::compass, s.time_us, is_finite(s.field))) return;
  Scalar roll = alignment_.roll(), pitch = alignment_.pitch();
  if (mode_ == EstimatorMode::waiting_for_attitude) {
    if (!alignment_.has_tilt()) return count(st, Status::not_initialised, st.unused);  // no tilt yet
  } else {
    const Euler<Scalar> e = euler_from_body_to_nav(attitude_record(s.time_us).body_to_nav());
    roll = e.phi, pitch = e.theta;
  }
  Scalar yaw = Scalar(0);
  Vec3 h = Vec3::Zero();
  Status cs = heading_from_magnetic_field(s.field, roll, pitch, config_.magnetic_declination, yaw);
  if (cs == Status::ok) cs = heading_jacobian(s.field, roll, pitch, h);
  if (cs != Status::ok) return count(st, cs, st.invalid);
  // The heading was compensated with the filter's own roll and pitch: its Jacobian is the field's
  // (heading_jacobian), so a tilt error is not fed back as a yaw error.
  const Scalar sigma = config_.sigma_magnetometer_heading;
  apply_attitude_sensor(Sensor::compass, s.time_us, Vec3(yaw, Scalar(0), Scalar(0)), [&] { alignment_.compass(yaw); },
                        [&](auto& f, const Quat& q) { return f.update_heading_at(q, yaw, h, sigma); });
}

}  // namespace heliest

#pragma once
// Message -> sample: a decoded CAN message (or sensor CSV record) as the Estimator's input, one way
// for every program that feeds an Estimator (heliest-run, heliest-soak, through io::EstimatorLoop):
// 3502 increments and 4007 rates rotated to the body, inclinometers and compass as they are, 4003
// accelerometer and 4004 magnetometer vectors rotated and calibrated (raw_samples.hpp, the one place
// the settings' SensorFrames are applied), 4002 GPS fixes as NED positions about a local frame with
// the accuracy (4005) and velocity (4006) that came just before them with the same time tag. Times
// are heliest::TimeUs throughout. The IMU's interval is its own dt when the input gives one (sensor
// CSV version 2), else taken from its time tags (each increment's interval; the shortest seen as the
// nominal one), so that any IMU rate works without configuration.
#include <cstdint>
#include <optional>
#include <variant>

#include "can/local_frame.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/samples.hpp"
#include "io/raw_samples.hpp"
#include "settings/sensor_frames.hpp"

namespace heliest::io {

enum class InputKind {
  kImu,           // an increment (or rates) was pushed: the caller steps the Estimator
  kInclinometer,  // an aiding sample was pushed
  kCompass,
  kGps,
  kAccelerometer,  // a raw sample was converted and pushed (or, before the Estimator takes raw
  kMagnetometer,   // samples, converted and counted in raw_not_pushed)
  kGpsExtra,  // 4005 / 4006: kept for the 4002 fix with the same time tag
  kInvalid,   // rejected: a negative GPS accuracy, a velocity without accuracy, no magnetic field
  kNoFix,     // a GPS message without a fix: not pushed
  kNotInput,  // 3500 / 3501 and the like: not an estimator input
};

struct InputCounts {
  std::uint64_t imu = 0, inclinometer = 0, compass = 0, gps = 0;  // samples pushed
  std::uint64_t accelerometer = 0, magnetometer = 0;              // raw samples converted
  std::uint64_t raw_not_pushed = 0;  // of those, not pushed: an estimator type that does not take them
  std::uint64_t gps_with_accuracy = 0, gps_with_velocity = 0;  // fixes pushed with 4005 / 4006
  std::uint64_t gps_extras_unmatched = 0;  // 4005 / 4006 whose time tag matched no following fix
  std::uint64_t invalid_accuracy = 0;      // 4005 / 4006 rejected (negative, or a velocity accuracy <= 0)
  std::uint64_t no_magnetic_field = 0;     // magnetometer samples rejected (below kMinMagneticField)
  std::uint64_t no_fix = 0;      // 4002 with fix quality 0
  std::uint64_t not_inputs = 0;  // 3500 / 3501 messages
};

class EstimatorInput {
 public:
  // origin: the local frame's; empty: the first fix becomes it. frames: the sensors' rotations and
  // the magnetometer's calibration (identity: sensor axes are body axes, no calibration).
  explicit EstimatorInput(std::optional<Geodetic> origin = std::nullopt, const SensorFrames& frames = {})
      : frames_(frames) {
    if (origin) frame_.emplace(*origin);
  }

  // Pushes m, tagged t (its unwrapped time tag), into est. dt_s: an increment's own interval (> 0),
  // or 0 to take it from the time tags.
  template <class Est>
  InputKind push(Est& est, const can::AnyMessage& m, TimeUs t, double dt_s = 0) {
    const InputKind k = convert(est, m, t, dt_s);
    switch (k) {
      case InputKind::kImu: ++counts_.imu; break;
      case InputKind::kInclinometer: ++counts_.inclinometer; break;
      case InputKind::kCompass: ++counts_.compass; break;
      case InputKind::kGps: ++counts_.gps; break;
      case InputKind::kAccelerometer: ++counts_.accelerometer; break;
      case InputKind::kMagnetometer: ++counts_.magnetometer; break;
      case InputKind::kGpsExtra: break;
      case InputKind::kInvalid: break;  // counted by reason in convert
      case InputKind::kNoFix: ++counts_.no_fix; break;
      case InputKind::kNotInput: ++counts_.not_inputs; break;
    }
    return k;
  }

  const SensorFrames& sensor_frames() const { return frames_; }

  const std::optional<LocalFrame>& frame() const { return frame_; }
  const InputCounts& counts() const { return counts_; }
  // The IMU interval measured from the increments' time tags; 0 until two have arrived.
  TimeUs imu_period_us() const { return imu_period_us_; }

 private:
  // Pushes a raw sample where the Estimator takes it (the seam, raw_samples.hpp), else counts it.
  template <class Est, class S>
  void push_raw(Est& est, const S& s) {
    if constexpr (kEstimatorTakesRawSamples<Est>) est.push(s);
    else ++counts_.raw_not_pushed;
  }

  template <class Est>
  InputKind convert(Est& est, const can::AnyMessage& m, TimeUs t, double dt_s) {
    using Scalar = typename std::decay_t<decltype(est.estimate().position)>::Scalar;
    if (const auto* x = std::get_if<can::ImuIncrement>(&m)) {
      // An increment covers the interval since the previous one: that interval, unless increments
      // were lost in between (more than 1.5 nominal intervals), when it covers one nominal interval
      // and the Estimator bridges the rest. Nominal: the shortest interval seen.
      const TimeUs interval = have_imu_ && t > last_imu_us_ ? t - last_imu_us_ : 0;
      if (interval > 0 && (imu_period_us_ == 0 || interval < imu_period_us_)) imu_period_us_ = interval;
      have_imu_ = true;
      last_imu_us_ = t;
      // The input's own interval when it gives one; else 0 (the configured period) until one is known.
      const Scalar dt = dt_s > 0 ? Scalar(dt_s)
                                 : seconds<Scalar>(interval > 0 && 2 * interval <= 3 * imu_period_us_ ? interval
                                                                                                    : imu_period_us_);
      est.push(raw::imu_increment<Scalar>(*x, t, dt, frames_));
      return InputKind::kImu;
    }
    if (const auto* x = std::get_if<can::ImuRate>(&m)) {
      const TimeUs interval = have_imu_ && t > last_imu_us_ ? t - last_imu_us_ : 0;
      if (interval > 0 && (imu_period_us_ == 0 || interval < imu_period_us_)) imu_period_us_ = interval;
      have_imu_ = true;
      last_imu_us_ = t;
      est.push(raw::imu_rate<Scalar>(*x, t, frames_));
      return InputKind::kImu;
    }
    if (const auto* x = std::get_if<can::AccelerometerVector>(&m)) {
      push_raw(est, raw::accelerometer<Scalar>(*x, t, frames_));
      return InputKind::kAccelerometer;
    }
    if (const auto* x = std::get_if<can::MagnetometerVector>(&m)) {
      MagnetometerSample<Scalar> s;
      if (!raw::magnetometer(*x, t, frames_, s)) return ++counts_.no_magnetic_field, InputKind::kInvalid;
      push_raw(est, s);
      return InputKind::kMagnetometer;
    }
    if (const auto* x = std::get_if<can::GpsAccuracy>(&m)) {
      if (!(x->horizontal >= 0) || !(x->vertical >= 0)) return ++counts_.invalid_accuracy, InputKind::kInvalid;
      if (have_accuracy_) ++counts_.gps_extras_unmatched;  // an earlier one no fix took
      accuracy_ = *x;
      accuracy_us_ = t;
      have_accuracy_ = true;
      return InputKind::kGpsExtra;
    }
    if (const auto* x = std::get_if<can::GpsVelocity>(&m)) {
      if (!(x->accuracy > 0)) return ++counts_.invalid_accuracy, InputKind::kInvalid;
      if (have_velocity_) ++counts_.gps_extras_unmatched;
      velocity_ = *x;
      velocity_us_ = t;
      have_velocity_ = true;
      return InputKind::kGpsExtra;
    }
    if (const auto* x = std::get_if<can::Inclinometers>(&m)) {
      InclinometerSample<Scalar> s;
      s.time_us = t;
      s.roll = Scalar(x->roll);
      s.pitch = Scalar(x->pitch);
      est.push(s);
      return InputKind::kInclinometer;
    }
    if (const auto* x = std::get_if<can::CompassYaw>(&m)) {
      CompassSample<Scalar> s;
      s.time_us = t;
      s.yaw = Scalar(x->yaw);
      est.push(s);
      return InputKind::kCompass;
    }
    if (const auto* x = std::get_if<can::GpsFix>(&m)) {
      // The accuracy and velocity sent just before this fix belong to it when their tags match.
      const bool with_acc = have_accuracy_ && accuracy_us_ == t, with_vel = have_velocity_ && velocity_us_ == t;
      counts_.gps_extras_unmatched += (have_accuracy_ && !with_acc) + (have_velocity_ && !with_vel);
      have_accuracy_ = have_velocity_ = false;
      if (x->quality == static_cast<std::uint16_t>(can::FixQuality::kNone)) return InputKind::kNoFix;
      const Geodetic g{x->latitude, x->longitude, x->altitude};
      if (!frame_) frame_.emplace(g);
      const Ned n = frame_->to_ned(g);
      GpsSample<Scalar> s;
      s.time_us = t;
      s.position = Vector3<Scalar>(Scalar(n.north), Scalar(n.east), Scalar(n.down));
      if (with_acc) {  // 0: not reported, the configured sigma (GpsSample's convention too)
        s.sigma = Scalar(accuracy_.horizontal);
        s.sigma_down = Scalar(accuracy_.vertical);
        ++counts_.gps_with_accuracy;
      }
      if (with_vel) {
        s.velocity = Vector3<Scalar>(Scalar(velocity_.velocity_north), Scalar(velocity_.velocity_east),
                                     Scalar(velocity_.velocity_down));
        s.velocity_sigma = Scalar(velocity_.accuracy);
        ++counts_.gps_with_velocity;
      }
      est.push(s);
      return InputKind::kGps;
    }
    return InputKind::kNotInput;
  }

  SensorFrames frames_;
  std::optional<LocalFrame> frame_;
  InputCounts counts_;
  can::GpsAccuracy accuracy_;  // waiting for their fix (when have_*_)
  can::GpsVelocity velocity_;
  TimeUs accuracy_us_ = 0, velocity_us_ = 0;
  bool have_accuracy_ = false, have_velocity_ = false;
  TimeUs last_imu_us_ = 0, imu_period_us_ = 0;
  bool have_imu_ = false;
};

}  // namespace heliest::io

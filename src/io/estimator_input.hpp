#pragma once
// Message -> sample: a decoded CAN message as the Estimator's input, one way for every program that
// feeds an Estimator from frames (heliest-run, heliest-soak, through io::EstimatorLoop): 3502
// increments, inclinometers and compass as they are, 4002 GPS fixes as NED positions about a local
// frame. Times are heliest::TimeUs throughout. The IMU's interval is taken from its own time tags
// (each increment's interval; the shortest seen as the nominal one), so that any IMU rate works
// without configuration.
#include <cstdint>
#include <optional>
#include <variant>

#include "can/local_frame.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/samples.hpp"

namespace heliest::io {

enum class InputKind {
  kImu,           // an increment was pushed: the caller steps the Estimator
  kInclinometer,  // an aiding sample was pushed
  kCompass,
  kGps,
  kNoFix,     // a GPS message without a fix: not pushed
  kNotInput,  // 3500 / 3501 and the like: not an estimator input
};

struct InputCounts {
  std::uint64_t imu = 0, inclinometer = 0, compass = 0, gps = 0;  // samples pushed
  std::uint64_t no_fix = 0;      // 4002 with fix quality 0
  std::uint64_t not_inputs = 0;  // 3500 / 3501 messages
};

class EstimatorInput {
 public:
  // origin: the local frame's; empty: the first fix becomes it.
  explicit EstimatorInput(std::optional<Geodetic> origin = std::nullopt) {
    if (origin) frame_.emplace(*origin);
  }

  // Pushes m, tagged t (its unwrapped time tag), into est.
  template <class Est>
  InputKind push(Est& est, const can::AnyMessage& m, TimeUs t) {
    const InputKind k = convert(est, m, t);
    switch (k) {
      case InputKind::kImu: ++counts_.imu; break;
      case InputKind::kInclinometer: ++counts_.inclinometer; break;
      case InputKind::kCompass: ++counts_.compass; break;
      case InputKind::kGps: ++counts_.gps; break;
      case InputKind::kNoFix: ++counts_.no_fix; break;
      case InputKind::kNotInput: ++counts_.not_inputs; break;
    }
    return k;
  }

  const std::optional<LocalFrame>& frame() const { return frame_; }
  const InputCounts& counts() const { return counts_; }
  // The IMU interval measured from the increments' time tags; 0 until two have arrived.
  TimeUs imu_period_us() const { return imu_period_us_; }

 private:
  template <class Est>
  InputKind convert(Est& est, const can::AnyMessage& m, TimeUs t) {
    using Scalar = typename std::decay_t<decltype(est.estimate().position)>::Scalar;
    if (const auto* x = std::get_if<can::ImuIncrement>(&m)) {
      // An increment covers the interval since the previous one: that interval, unless increments
      // were lost in between (more than 1.5 nominal intervals), when it covers one nominal interval
      // and the Estimator bridges the rest. Nominal: the shortest interval seen.
      const TimeUs interval = have_imu_ && t > last_imu_us_ ? t - last_imu_us_ : 0;
      if (interval > 0 && (imu_period_us_ == 0 || interval < imu_period_us_)) imu_period_us_ = interval;
      have_imu_ = true;
      last_imu_us_ = t;
      ImuSample<Scalar> s;
      s.time_us = t;
      // 0 (the configured period) until an interval is known.
      s.dt = seconds<Scalar>(interval > 0 && 2 * interval <= 3 * imu_period_us_ ? interval : imu_period_us_);
      s.delta_theta = Vector3<Scalar>(Scalar(x->delta_theta[0]), Scalar(x->delta_theta[1]), Scalar(x->delta_theta[2]));
      s.delta_velocity =
          Vector3<Scalar>(Scalar(x->delta_velocity[0]), Scalar(x->delta_velocity[1]), Scalar(x->delta_velocity[2]));
      est.push(s);
      return InputKind::kImu;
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
      if (x->quality == static_cast<std::uint16_t>(can::FixQuality::kNone)) return InputKind::kNoFix;
      const Geodetic g{x->latitude, x->longitude, x->altitude};
      if (!frame_) frame_.emplace(g);
      const Ned n = frame_->to_ned(g);
      GpsSample<Scalar> s;
      s.time_us = t;
      s.position = Vector3<Scalar>(Scalar(n.north), Scalar(n.east), Scalar(n.down));
      est.push(s);
      return InputKind::kGps;
    }
    return InputKind::kNotInput;
  }

  std::optional<LocalFrame> frame_;
  InputCounts counts_;
  TimeUs last_imu_us_ = 0, imu_period_us_ = 0;
  bool have_imu_ = false;
};

}  // namespace heliest::io

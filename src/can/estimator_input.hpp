#pragma once
// A decoded message as the Estimator's input, one way for every program that feeds an Estimator
// from CAN frames (heliest-run, heliest-soak): 3502 increments, inclinometers and compass as they
// are, 4002 GPS fixes as NED positions about a local frame.
#include <cstdint>
#include <optional>
#include <variant>

#include "can/local_frame.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/estimator/samples.hpp"

namespace heliest::can_io {

enum class InputKind {
  kImu,       // an increment was pushed: the caller steps the Estimator
  kAiding,    // an inclinometer, compass or GPS sample was pushed
  kNoFix,     // a GPS message without a fix: not pushed
  kNotInput,  // 3500 / 3501 and the like: not an estimator input
};

// Pushes m, tagged t_us, into est. A fix is placed about `frame`; when it is empty the first fix
// becomes its origin.
template <class Est>
InputKind push_message(Est& est, const can::AnyMessage& m, TimeUs t_us, std::optional<can::LocalFrame>& frame) {
  if (const auto* x = std::get_if<can::ImuIncrement>(&m)) {
    ImuSample<double> s;
    s.time_us = t_us;
    s.delta_theta = Eigen::Vector3d(x->delta_theta[0], x->delta_theta[1], x->delta_theta[2]);
    s.delta_velocity = Eigen::Vector3d(x->delta_velocity[0], x->delta_velocity[1], x->delta_velocity[2]);
    est.push(s);
    return InputKind::kImu;
  }
  if (const auto* x = std::get_if<can::Inclinometers>(&m)) {
    est.push(InclinometerSample<double>{t_us, x->roll, x->pitch});
    return InputKind::kAiding;
  }
  if (const auto* x = std::get_if<can::CompassYaw>(&m)) {
    est.push(CompassSample<double>{t_us, x->yaw});
    return InputKind::kAiding;
  }
  if (const auto* x = std::get_if<can::GpsFix>(&m)) {
    if (x->quality == static_cast<std::uint16_t>(can::FixQuality::kNone)) return InputKind::kNoFix;
    const can::Geodetic g{x->latitude, x->longitude, x->altitude};
    if (!frame) frame.emplace(g);
    const can::Ned n = frame->to_ned(g);
    GpsSample<double> s;
    s.time_us = t_us;
    s.position = Eigen::Vector3d(n.north, n.east, n.down);
    est.push(s);
    return InputKind::kAiding;
  }
  return InputKind::kNotInput;
}

}  // namespace heliest::can_io

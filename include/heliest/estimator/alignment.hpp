#pragma once
// Alignment and re-initialisation of the Estimator.
//
// Alignment (at rest, or after an in-flight re-initialisation): the first inclinometer sample gives
// roll and pitch, the first compass sample yaw; with both the attitude filter starts there. The
// first GPS fix then starts the translational filter.
//
// Re-initialisation carry: after an IMU gap too long to bridge, the translational filter restarts
// at the first fix not at rest but with the velocity it had, plus the mean acceleration over the
// recorded steps times the time carried. One step's acceleration is as noisy as the accelerometers
// (sigma_q / sqrt(dt), 0.5 m/s^2 at 100 Hz); over T it is sigma_q / sqrt(T). The velocity variance
// adds the filter's random walk (sigma_q^2 per second) and that of the mean acceleration times the
// time carried. (Dead reckoning, the unaided baseline, restarts at rest.)

#include "heliest/common/time.hpp"
#include "heliest/math/euler.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

template <typename Scalar>
class Alignment {
 public:
  void inclinometers(Scalar roll, Scalar pitch) { roll_ = roll, pitch_ = pitch, have_tilt_ = true; }
  void compass(Scalar yaw) { yaw_ = yaw, have_yaw_ = true; }
  bool ready() const { return have_tilt_ && have_yaw_; }
  /// The tilt so far (a magnetometer's heading needs it while aligning).
  bool has_tilt() const { return have_tilt_; }
  Scalar roll() const { return roll_; }
  Scalar pitch() const { return pitch_; }
  Quaternion<Scalar> attitude() const { return quaternion_from_euler(Euler<Scalar>{roll_, pitch_, yaw_}); }
  void reset() { have_tilt_ = have_yaw_ = false; }

 private:
  Scalar roll_ = Scalar(0), pitch_ = Scalar(0), yaw_ = Scalar(0);
  bool have_tilt_ = false, have_yaw_ = false;
};

template <typename Scalar>
class VelocityCarry {
 public:
  using Vec3 = Vector3<Scalar>;

  /// At the re-initialisation (time t): the velocity u and, when has_mean, the mean acceleration a
  /// over span seconds; sigma_q is the translational filter's random walk (m/s/sqrt(s)).
  void capture(TimeUs t, const Vec3& u, bool has_mean, const Vec3& a, Scalar span, Scalar sigma_q) {
    active_ = true;
    t_ = t, u_ = u, sigma_q_ = sigma_q;
    a_ = has_mean ? a : Vec3::Zero();
    a_variance_ = has_mean ? sigma_q * sigma_q / span : Scalar(0);
  }
  bool active() const { return active_; }
  void cancel() { active_ = false; }

  /// At the first fix (time t): the start velocity, and the velocity variances (the tail of the
  /// initial diagonal d) widened for the time carried. Ends the carry.
  Vec3 release(TimeUs t, Vector6<Scalar>& d) {
    if (!active_) return Vec3::Zero();
    active_ = false;
    const Scalar elapsed = t > t_ ? seconds<Scalar>(t - t_) : Scalar(0);
    d.template tail<3>().array() += sigma_q_ * sigma_q_ * elapsed + a_variance_ * elapsed * elapsed;
    return u_ + a_ * elapsed;
  }

 private:
  bool active_ = false;
  TimeUs t_ = 0;
  Vec3 u_ = Vec3::Zero(), a_ = Vec3::Zero();
  Scalar sigma_q_ = Scalar(0), a_variance_ = Scalar(0);
};

}  // namespace heliest

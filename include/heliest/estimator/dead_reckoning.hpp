#pragma once
// heliest::DeadReckoning: the paper's comparison baseline (section 5). Attitude from the gyros alone,
// with the same eq. 10 propagation as the filter but no updates and no bias estimate; position and
// velocity from the accelerometers rotated by that attitude (NominalMotion: the nominal integration
// only; no covariance, no steady-state gain, nothing solved at construction).

#include <cmath>

#include "heliest/attitude/gyro_integrator.hpp"
#include "heliest/attitude/propagation.hpp"
#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/translation/nominal_motion.hpp"
#include "heliest/translation/translation_filter_config.hpp"

namespace heliest {

template <typename Scalar>
class DeadReckoning {
 public:
  using Quat = Quaternion<Scalar>;
  using Vec3 = Vector3<Scalar>;

  /// Takes gravity and the interval limits (min_dt, max_dt) from the translational settings,
  /// validated here (config_status(): bad_noise unless gravity is finite and 0 < min_dt < max_dt).
  explicit DeadReckoning(const TranslationFilterConfig<Scalar>& translation = TranslationFilterConfig<Scalar>())
      : min_dt_(translation.min_dt), max_dt_(translation.max_dt) {
    motion_.gravity = Vec3(Scalar(0), Scalar(0), translation.gravity);
    const bool ok =
        std::isfinite(translation.gravity) && min_dt_ > Scalar(0) && max_dt_ > min_dt_ && std::isfinite(max_dt_);
    config_status_ = ok ? Status::ok : Status::bad_noise;
  }

  Status config_status() const { return config_status_; }

  /// Starts from a known attitude, position (m, NED) and velocity (m/s).
  Status initialise(const Quat& q0, const Vec3& r0 = Vec3::Zero(), const Vec3& u0 = Vec3::Zero()) {
    if (const Status s = initialise_attitude(q0); s != Status::ok) return s;
    return initialise_position(r0, u0);
  }

  /// Starts the attitude only; position follows with initialise_position().
  Status initialise_attitude(const Quat& q0) {
    if (config_status_ != Status::ok) return config_status_;
    if (!is_finite(q0.coeffs())) return Status::non_finite_input;
    q_ = q0.normalized().canonical();
    gyro_.reset();
    attitude_ = true;
    return Status::ok;
  }
  Status initialise_position(const Vec3& r0, const Vec3& u0 = Vec3::Zero()) {
    if (!is_finite(r0) || !is_finite(u0)) return Status::non_finite_input;
    motion_.start(r0, u0);
    position_ = true;
    return Status::ok;
  }

  /// Forgets the state (both attitude and position wait for initialisation again).
  void reset() { attitude_ = position_ = false; }

  /// Increments over dt: delta-theta (rad) and delta-velocity (m/s), body axes.
  Status propagate_increment(const Vec3& delta_theta, const Vec3& delta_velocity, Scalar dt) {
    if (const Status s = check(delta_theta, delta_velocity, dt); s != Status::ok) return s;
    Vec3 w0, w1;
    gyro_.from_increment(delta_theta, dt, Vec3::Zero(), w0, w1);
    q_ = propagate_quaternion(q_, w0, w1, dt).canonical();
    if (position_) motion_.propagate_increment(delta_velocity, q_.body_to_nav(), dt);
    return Status::ok;
  }

  /// Rates (rad/s) and specific force (m/s^2) at the end of the interval.
  Status propagate(const Vec3& omega, const Vec3& specific_force, Scalar dt) {
    if (const Status s = check(omega, specific_force, dt); s != Status::ok) return s;
    Vec3 w0, w1;
    gyro_.from_rate(omega, Vec3::Zero(), w0, w1);
    q_ = propagate_quaternion(q_, w0, w1, dt).canonical();
    if (position_) motion_.propagate(specific_force, q_.body_to_nav(), dt);
    return Status::ok;
  }

  const Quat& quaternion() const { return q_; }
  const Vec3& position() const { return motion_.r; }
  const Vec3& velocity() const { return motion_.u; }
  bool initialised() const { return attitude_; }
  bool position_initialised() const { return position_; }

 private:
  Status check(const Vec3& a, const Vec3& b, Scalar dt) const {
    if (!attitude_) return Status::not_initialised;
    if (!is_finite(a) || !is_finite(b)) return Status::non_finite_input;
    if (!is_finite(dt) || !(dt >= min_dt_) || !(dt <= max_dt_)) return Status::bad_dt;
    return Status::ok;
  }

  Quat q_;
  GyroIntegrator<Scalar> gyro_;
  NominalMotion<Scalar> motion_;
  Scalar min_dt_, max_dt_;
  Status config_status_ = Status::ok;
  bool attitude_ = false, position_ = false;
};

}  // namespace heliest

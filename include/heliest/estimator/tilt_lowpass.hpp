#pragma once
// The tilt windows low-passed in the gyros' own frame (EstimatorConfig::tilt_lowpass_us).
//
// A frame G that the gyros alone carry: turned at every IMU step as the propagation turned the
// estimate (C(g') = C(q') C(q)^T C(g), JPL, C: navigation or G axes into body axes) and never by an
// update. Gravity stays put in it but for the gyros' own errors, whatever the updates do to the
// estimate, so a low-pass there forgets nothing it should not. A window's mean in the estimate's
// navigation axes is turned into G by D = C(g)^T C(q), through two first-order stages with time
// constant tau each (gain dt / (tau + dt)), and back by D^T: the vehicle's own acceleration a = dv/dt
// of a bounded velocity is attenuated by 1 / (1 + (2 pi f tau)^2) at f, gravity passes.
//
// The price is the frame's drift over the output's lag: the output is a weighted mean of past
// inputs, and the lags in angle turned and in time (x - stage(x) through the same stages) bound the
// drift's variance (lag_sigma).

#include <cmath>

#include "heliest/common/time.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

template <typename Scalar>
class TiltLowpass {
 public:
  using Vec3 = Vector3<Scalar>;
  using Quat = Quaternion<Scalar>;

  /// Forget everything: the next window starts the stages (after a gap, a saturation, a re-alignment).
  void reset() { have_ = false; }
  bool running() const { return have_; }

  /// One IMU step: the estimate's propagation turned it from q_before to q_after, by angle `turn`
  /// (rad) over dt (s).
  void propagate(const Quat& q_before, const Quat& q_after, Scalar turn, Scalar dt) {
    frame_ = (q_after * q_before.conjugate() * frame_).normalized();
    lag_turn_ += Vector2<Scalar>::Constant(turn), lag_time_ += Vector2<Scalar>::Constant(dt);
  }

  /// A window's mean (navigation axes of the estimate q) at time t through the stages of time
  /// constant tau_us (> 0); the output in the same axes.
  Vec3 filter(const Vec3& mean_nav, const Quat& q, TimeUs t, TimeUs tau_us) {
    if (!have_) frame_ = q;  // D = I at the start
    const Matrix3<Scalar> C = q.rotation_matrix(), G = frame_.rotation_matrix();
    const Vec3 u = G.transpose() * (C * mean_nav);
    if (!have_) {
      stage_[0] = stage_[1] = u, have_ = true;
      lag_turn_.setZero(), lag_time_.setZero();
    } else {
      const TimeUs dt = t > time_us_ ? t - time_us_ : TimeUs(0);
      const Scalar k = Scalar(dt) / Scalar(tau_us + dt);
      stage_[0] += k * (u - stage_[0]);
      stage_[1] += k * (stage_[0] - stage_[1]);
      for (Vector2<Scalar>* lag : {&lag_turn_, &lag_time_}) {
        (*lag)(0) *= Scalar(1) - k;
        (*lag)(1) -= k * ((*lag)(1) - (*lag)(0));
      }
    }
    time_us_ = t;
    return C.transpose() * (G * stage_[1]);
  }

  /// The output's lag: angle turned (rad) and time (s) since its weighted mean input.
  Scalar lag_turn() const { return lag_turn_(1); }
  Scalar lag_time() const { return lag_time_(1); }

  /// The sigma (rad) of the output's direction from the frame's drift over the lag: a random walk of
  /// variance sigma_scale^2 per radian turned (theta_c = 1 rad, as process_noise.hpp has it) and
  /// sigma_r^2 per second, and a bias error of variance bias_variance (per axis) over the lag L. The
  /// weighted mean of a walk's increments over lags L_i has variance sum_ij w_i w_j s^2 min(L_i, L_j),
  /// at most s^2 sum_i w_i L_i (min <= mean): the walk's variance at the mean lag; a bias error b
  /// drifts it by exactly b L.
  Scalar lag_sigma(Scalar sigma_scale, Scalar sigma_r, Scalar bias_variance) const {
    const Scalar L = lag_time();
    return std::sqrt(sigma_scale * sigma_scale * lag_turn() + sigma_r * sigma_r * L + bias_variance * L * L);
  }

 private:
  Quat frame_;
  Vec3 stage_[2] = {Vec3::Zero(), Vec3::Zero()};
  Vector2<Scalar> lag_turn_ = Vector2<Scalar>::Zero(), lag_time_ = Vector2<Scalar>::Zero();
  TimeUs time_us_ = 0;
  bool have_ = false;
};

}  // namespace heliest

#pragma once
// The average of a vector sensor over consecutive windows of a fixed period: the accelerometer's
// specific force (or the IMU's own, with tilt_from_imu) averaged over the attitude-sensor period
// before it is fused as the gravity direction (the Estimator hands it the samples in navigation
// axes once aligned, so a rotation during the window does not smear the mean). A real IMU's accelerometers see vibration of several
// m/s^2 at the rotor's frequencies; the window's mean is the tilt sensor the paper's inclinometers
// (pendulums, mechanically low-passed) were.
//
// Windows are [start, start + period), start advancing by whole periods (or jumping to a sample
// after a gap). A window is complete when the first sample at or after its end arrives; that sample
// opens the next one. The window's mean is weighted (an IMU increment by its interval), and so is
// its time of validity, the weighted mean of the samples' times. No heap; single thread.

#include <cmath>
#include <cstdint>

#include "heliest/common/time.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

template <typename Scalar>
class VectorAverage {
 public:
  using Vec3 = Vector3<Scalar>;

  struct Window {
    TimeUs time_us = 0;               ///< weighted mean time of the samples
    Vec3 mean = Vec3::Zero();         ///< weighted mean vector
    std::uint32_t samples = 0;        ///< how many samples went into it
  };

  /// Adds the vector v valid at t_us with weight w (> 0; 1 for equal samples, an interval for an
  /// increment: then pass the increment as w v). `window_time_us` is the time that decides the
  /// window (the sample's time tag; for an increment valid at its midpoint, its end). True when
  /// this sample completed the previous window: it is in `done` (the sample is in the next window).
  bool add(TimeUs window_time_us, TimeUs t_us, const Vec3& weighted_v, Scalar w, TimeUs period_us) {
    bool completed = false;
    if (n_ > 0 && window_time_us - start_us_ >= period_us) {
      done_.time_us = ref_us_ + TimeUs(std::lround(t_sum_ / w_sum_ * Scalar(1e6)));
      done_.mean = v_sum_ / w_sum_;
      done_.samples = n_;
      completed = true;
      const TimeUs next = start_us_ + period_us;
      start_us_ = window_time_us - next >= period_us ? window_time_us : next;  // after a gap: restart
      n_ = 0;
    }
    if (n_ == 0) {
      if (!completed && !started_) start_us_ = window_time_us;
      started_ = true;
      ref_us_ = t_us, v_sum_.setZero(), w_sum_ = Scalar(0), t_sum_ = Scalar(0);
    }
    v_sum_ += weighted_v;
    w_sum_ += w;
    t_sum_ += w * seconds<Scalar>(t_us - ref_us_);
    ++n_;
    return completed;
  }

  const Window& done() const { return done_; }
  std::uint32_t pending() const { return n_; }

  /// Forgets the open window (after a re-initialisation).
  void reset() { n_ = 0, started_ = false; }

 private:
  TimeUs start_us_ = 0, ref_us_ = 0;
  Vec3 v_sum_ = Vec3::Zero();
  Scalar w_sum_ = Scalar(0), t_sum_ = Scalar(0);
  std::uint32_t n_ = 0;
  bool started_ = false;
  Window done_;
};

}  // namespace heliest

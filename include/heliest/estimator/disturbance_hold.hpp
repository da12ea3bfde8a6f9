#pragma once
// How disturbed a vector sensor has been lately: a peak of its disturbance (an angle, rad) that
// decays with a time constant. The vector updates' sigmas follow each sample's own disturbance
// (attitude/adaptive_noise.hpp), but a sample can look clean in the middle of a disturbed stretch:
// an oscillating acceleration's norm passes through g twice a cycle while its direction is still
// off, a magnet's field passes through the reference strength as it turns. Held for a time
// constant tau, the disturbance keeps weighting those samples down until the stretch is over:
//   held(t) = max(x(t), held(t_prev) tau / (tau + t - t_prev)),
// the first-order decay exp(-dt / tau) to first order in dt / tau, discretised as the rest
// detector's low-pass is (stable for every dt, and no exponential in a firmware's flash).
// tau <= 0 holds nothing (each sample's own disturbance alone).
//
// A disturbance held for tau is one error shared by the samples within tau of each other, not an
// independent one per sample: N = tau / interval samples of one stretch average their noise down
// but not their shared error. So the held angle is charged to each sample as sqrt(N) times itself
// (inflated(): N samples of sigma sqrt(N) carry the information of one of sigma), as for any
// measurement error correlated over N samples. No heap; single thread.

#include <cmath>

#include "heliest/common/time.hpp"

namespace heliest {

/// The part of a sample's disturbance angle x that stands out of the sensor's own direction noise
/// sigma0: x - sigma0, 0 below. A static error within the noise (a calibration's residual, a
/// small tilt error seen through the dip) is not a disturbance to hold and charge again.
template <typename Scalar>
Scalar disturbance_beyond(Scalar x, Scalar sigma0) {
  return x > sigma0 ? x - sigma0 : Scalar(0);
}

template <typename Scalar>
class DisturbanceHold {
 public:
  /// One sample's disturbance x (>= 0; NaN counts as no information and leaves the peak) at t;
  /// returns the held peak. A time before the previous sample's decays nothing.
  Scalar observe(TimeUs t, Scalar x, TimeUs tau_us) {
    if (have_ && tau_us > 0 && t > t_us_) held_ *= Scalar(tau_us) / Scalar(tau_us + (t - t_us_));
    if (tau_us <= 0) held_ = Scalar(0);
    if (x > held_) held_ = x;
    interval_us_ = have_ && t > t_us_ ? t - t_us_ : 0;
    if (!have_ || t > t_us_) t_us_ = t;
    have_ = true;
    return held_;
  }

  Scalar held() const { return held_; }

  /// The held angle as charged to one sample: held * sqrt(tau / interval), with the interval since
  /// the previous sample (no inflation for the first sample, or when tau <= interval).
  Scalar inflated(TimeUs tau_us) const {
    if (interval_us_ <= 0 || tau_us <= interval_us_) return held_;
    return held_ * std::sqrt(Scalar(tau_us) / Scalar(interval_us_));
  }
  void reset() { held_ = Scalar(0), have_ = false, interval_us_ = 0; }

 private:
  Scalar held_ = Scalar(0);
  TimeUs t_us_ = 0, interval_us_ = 0;
  bool have_ = false;
};

}  // namespace heliest

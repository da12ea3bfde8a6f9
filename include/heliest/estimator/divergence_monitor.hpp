#pragma once
// Divergence monitor of the attitude filter. Per attitude sensor (channel 0: inclinometers, 1:
// compass), the moving average over the last `window` fused samples of their NIS per degree of
// freedom, which is 1 for a consistent filter. For a consistent filter the NIS are independent
// chi-square(dof), so the average is exactly chi-square(window dof) / (window dof): with the
// default window 40 and limit 3 it exceeds the limit with probability P(chi2_40 > 120) = 6.4e-10
// per compass sample (1 dof) and P(chi2_80 > 240) = 6.8e-18 per inclinometer sample (2 dof)
// (measured: tests/estimator/test_divergence_monitor.cpp). Persistently above the limit, the
// filter's model no longer holds (a gyro bias step it believes impossible: its bias variance grows
// only by sigma_w^2 per second) and the caller re-opens its covariance; the windows then restart
// full of the consistent value 1.

#include <cstddef>
#include <cstdint>

namespace heliest {

template <typename Scalar>
class DivergenceMonitor {
 public:
  static constexpr std::size_t max_window = 64;

  /// limit <= 0 or window 0: off (never alarms). A window above max_window is not valid
  /// (EstimatorConfig validation refuses it); it is clamped to max_window.
  DivergenceMonitor(Scalar limit = Scalar(3), std::uint16_t window = 40)
      : limit_(limit), window_(window > max_window ? max_window : window) {
    reset();
  }

  /// One fused sample's NIS per degree of freedom on `channel` (0 or 1). True: alarm.
  bool observe(int channel, Scalar nis_per_dof) {
    if (!(limit_ > Scalar(0)) || window_ == 0) return false;
    Channel& c = channel_[channel];
    c.values[c.next] = nis_per_dof;
    c.next = (c.next + 1) % window_;
    return average(channel) > limit_;
  }

  /// The windows full of the consistent value 1 (at the start and after a re-opening).
  void reset() {
    for (Channel& c : channel_) {
      for (Scalar& v : c.values) v = Scalar(1);
      c.next = 0;
    }
  }

  /// The moving average of a channel (summed afresh: no drift of a running sum).
  Scalar average(int channel) const {
    if (window_ == 0) return Scalar(1);
    Scalar sum = Scalar(0);
    for (std::size_t i = 0; i < window_; ++i) sum += channel_[channel].values[i];
    return sum / Scalar(window_);
  }

 private:
  struct Channel {
    Scalar values[max_window];
    std::size_t next = 0;
  };
  Scalar limit_;
  std::size_t window_;
  Channel channel_[2];
};

}  // namespace heliest

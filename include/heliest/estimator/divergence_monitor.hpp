#pragma once
// Divergence monitor of the attitude filter. Per attitude sensor (channel 0: inclinometers, 1:
// compass), an exponential average of its fused samples' NIS per degree of freedom, which is 1 for
// a consistent filter: m += (x - m) / window. With weight a = 1/window per sample its stationary
// variance is (2/dof) a / (2 - a), that of a plain mean of (2 - a)/a = 2 window - 1 samples (39
// for the default 20). A consistent filter's average is then about Gamma(mean 1, shape
// 19.5 dof): above the default limit 3 with probability about 1e-9 per compass sample (1 dof),
// 2e-17 per inclinometer sample (2 dof) (measured: tests/estimator/test_divergence_monitor.cpp).
// Persistently above the limit, the filter's model no longer holds (a gyro bias step it believes
// impossible: its bias variance grows only by sigma_w^2 per second) and the caller re-opens its
// covariance, after which the averages restart at 1.

#include <cstdint>

namespace heliest {

template <typename Scalar>
class DivergenceMonitor {
 public:
  /// limit <= 0 or window 0: off (never alarms).
  DivergenceMonitor(Scalar limit = Scalar(3), std::uint16_t window = 20) : limit_(limit), window_(window) {}

  /// One fused sample's NIS per degree of freedom on `channel` (0 or 1). True: alarm.
  bool observe(int channel, Scalar nis_per_dof) {
    if (!(limit_ > Scalar(0)) || window_ == 0) return false;
    Scalar& m = average_[channel];
    m += (nis_per_dof - m) / Scalar(window_);
    return m > limit_;
  }

  /// After a re-opening: both averages back at the consistent value 1.
  void reset() { average_[0] = average_[1] = Scalar(1); }
  Scalar average(int channel) const { return average_[channel]; }

 private:
  Scalar limit_;
  std::uint16_t window_;
  Scalar average_[2] = {Scalar(1), Scalar(1)};
};

}  // namespace heliest

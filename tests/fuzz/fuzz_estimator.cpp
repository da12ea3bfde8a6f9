// Fuzz target: the Estimator (include/heliest/estimator/estimator.hpp), double and float, fed an
// arbitrary sequence of samples (estimator_input.hpp): any values, NaN and Inf, times that jump,
// repeat or go backwards, any interleaving. One step() per IMU sample, as the fixed-rate loop does.
// Oracles after every step: whatever the filters hold is finite, the quaternions are unit, the
// variances are non-negative, and no sensor has more outcomes counted than samples received.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "estimator_input.hpp"
#include "fuzz_check.hpp"
#include "heliest/estimator/estimator.hpp"

namespace {

using heliest_fuzz::Record;

template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

void check_counts(const heliest::SensorStatus& s, const char* name) {
  const std::uint64_t outcomes = std::uint64_t{s.dropped} + s.fused + s.gated + s.invalid + s.stale +
                                 s.out_of_order + s.unused + s.saturated + s.isolated + s.stuck + s.averaged;
  HELIEST_FUZZ_CHECK(outcomes <= s.received, "%s: %llu outcomes for %u samples", name,
                     static_cast<unsigned long long>(outcomes), s.received);
}

template <typename Scalar>
void check(const heliest::Estimate<Scalar>& e) {
  const double unit_tol = sizeof(Scalar) == 4 ? 1e-4 : 1e-9;
  if (e.mode != heliest::EstimatorMode::waiting_for_attitude) {
    HELIEST_FUZZ_CHECK(all_finite(e.attitude.coeffs()), "attitude not finite at step %u", e.steps);
    HELIEST_FUZZ_CHECK(std::abs(e.attitude.coeffs().norm() - 1.0) < unit_tol, "|q| = %.9g at step %u",
                       static_cast<double>(e.attitude.coeffs().norm()), e.steps);
    HELIEST_FUZZ_CHECK(all_finite(e.gyro_bias) && all_finite(e.rate), "bias or rate not finite at step %u", e.steps);
    HELIEST_FUZZ_CHECK(all_finite(e.attitude_variance) && (e.attitude_variance.array() >= 0).all(),
                       "attitude variance not finite and non-negative at step %u", e.steps);
    HELIEST_FUZZ_CHECK(all_finite(e.dr_attitude.coeffs()) &&
                           std::abs(e.dr_attitude.coeffs().norm() - 1.0) < unit_tol,
                       "dead-reckoned attitude not unit at step %u", e.steps);
  }
  if (e.mode == heliest::EstimatorMode::navigating) {
    HELIEST_FUZZ_CHECK(all_finite(e.position) && all_finite(e.velocity), "position or velocity not finite at step %u",
                       e.steps);
    HELIEST_FUZZ_CHECK(all_finite(e.translation_variance) && (e.translation_variance.array() >= 0).all(),
                       "translation variance not finite and non-negative at step %u", e.steps);
  }
  check_counts(e.imu, "imu");
  check_counts(e.inclinometer, "inclinometer");
  check_counts(e.compass, "compass");
  check_counts(e.gps, "gps");
}

template <typename Scalar>
void run(const std::uint8_t* data, std::size_t size) {
  heliest::Estimator<Scalar> est;
  heliest_fuzz::RecordReader in(data, size);
  Record r;
  heliest::TimeUs t = 0;
  while (in.next(r)) {
    // Wraps (modulo 2^64, done unsigned): hostile times too, beyond +-2^62 included.
    t = static_cast<heliest::TimeUs>(static_cast<std::uint64_t>(t) +
                                     static_cast<std::uint64_t>(static_cast<std::int64_t>(r.dt_us)));
    const auto f = [&](int i) { return static_cast<Scalar>(r.field[i]); };
    switch (r.kind & 3U) {
      case heliest_fuzz::kImu: {
        heliest::ImuSample<Scalar> s;
        s.time_us = t;
        s.dt = f(0);
        s.delta_theta << f(1), f(2), f(3);
        s.delta_velocity << f(4), f(5), f(6);
        s.rates = (r.kind & heliest_fuzz::kRatesBit) != 0;
        est.push(s);
        check(est.step(t));
        break;
      }
      case heliest_fuzz::kInclinometer: {
        heliest::InclinometerSample<Scalar> s;
        s.time_us = t;
        s.roll = f(0);
        s.pitch = f(1);
        est.push(s);
        break;
      }
      case heliest_fuzz::kCompass: {
        heliest::CompassSample<Scalar> s;
        s.time_us = t;
        s.yaw = f(0);
        est.push(s);
        break;
      }
      default: {
        heliest::GpsSample<Scalar> s;
        s.time_us = t;
        s.position << f(0), f(1), f(2);
        s.sigma = f(3);
        est.push(s);
      }
    }
    if (r.kind & heliest_fuzz::kExtraStepBit) check(est.step(t));
  }
  check(est.step(t));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run<double>(data, size);
  run<float>(data, size);
  return 0;
}

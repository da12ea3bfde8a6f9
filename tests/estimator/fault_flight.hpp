#pragma once
// A flight on the analytic turn (sensor_feed.hpp: the paper's noise figures, so the filters'
// covariances are the true error covariances) with a fault applied to the samples, and the checks
// every fault test makes:
// - after every step: finite state, unit quaternion, both P symmetric positive definite
//   (integrity.hpp's covariance_ok: LLT of the 6x6);
// - at 10 Hz outside the fault (and a stated recovery time after it), against the truth: the
//   6-state NEES of each filter. With consistent filters it is chi-square with 6 dof, so
//   P(NEES > chi2_6(1 - 1e-6)) = 1e-6 per check and, by the union bound, under 1e-3 over the at
//   most 2 x 1000 checks of a run: a run that exceeds it is inconsistent, not unlucky. The fraction
//   of per-axis errors beyond 3 sigma is reported (0.27 % expected).

#include <cmath>
#include <cstdio>
#include <functional>

#include "heliest/common/chi_square.hpp"
#include "heliest/estimator/estimator.hpp"
#include "heliest/estimator/integrity.hpp"
#include "sensor_feed.hpp"

namespace heliest::test {

template <typename S>
struct FaultHooks {
  // Each may change the sample or return false to drop it; t is the sample's time.
  std::function<bool(double t, ImuSample<S>&)> imu = [](double, ImuSample<S>&) { return true; };
  std::function<bool(double t, InclinometerSample<S>&)> inclinometer = [](double, InclinometerSample<S>&) { return true; };
  std::function<bool(double t, CompassSample<S>&)> compass = [](double, CompassSample<S>&) { return true; };
  std::function<bool(double t, GpsSample<S>&)> gps = [](double, GpsSample<S>&) { return true; };
  // True while the NEES is not checked (the fault and its recovery time).
  std::function<bool(double t)> excused = [](double) { return false; };
  // Called after every step.
  std::function<void(double t, const Estimator<S>&)> after_step = [](double, const Estimator<S>&) {};
};

struct FlightResult {
  long steps = 0, invariant_failures = 0, checks = 0, nees_over = 0;
  double max_nees_attitude = 0, max_nees_translation = 0;
  double frac_3sigma = 0;  // fraction of per-axis errors beyond 3 sigma at the checks
  double nees_bound = chi_square_quantile(1 - 1e-6, 6);
};

template <typename S>
EstimatorConfig<S> fault_config() {
  EstimatorConfig<S> cfg;
  cfg.translation.gravity = S(heliest::g0);
  cfg.attitude.initial_sigma_attitude = S(0.01);
  cfg.attitude.initial_sigma_bias = S(0.1 * heliest::pi / 180);
  cfg.translation.initial_sigma_position = S(0.1);
  cfg.translation.initial_sigma_velocity = S(0.1);
  return cfg;
}

/// True when the estimator's state and covariances pass the integrity check.
template <typename S>
bool invariants_hold(const Estimator<S>& est) {
  const auto& af = est.attitude_filter();
  const auto& tf = est.translation_filter();
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-12;
  if (af.initialised()) {
    if (!is_finite(af.quaternion().coeffs()) || !is_finite(af.bias())) return false;
    if (std::abs(double(af.quaternion().norm()) - 1) > tol) return false;
    if (!covariance_ok(af.covariance())) return false;
  }
  if (tf.initialised()) {
    if (!is_finite(tf.position()) || !is_finite(tf.velocity())) return false;
    if (!covariance_ok(tf.covariance())) return false;
  }
  return true;
}

/// Flies `seconds` from a known start (errors drawn from the initial covariance).
template <typename S>
FlightResult fly(Estimator<S>& est, SensorFeed& feed, double seconds, const FaultHooks<S>& h, double warmup = 5.0,
                 std::uint64_t seed = 5000) {
  FlightResult res;
  const EstimatorConfig<S>& cfg = est.config();
  Rng init(seed);
  const auto q0 = Quaternion<double>::from_rotation_vector(init.normal3() * double(cfg.attitude.initial_sigma_attitude)) *
                  feed.tr.attitude(0);
  est.initialise(q0.cast<S>(),
                 (feed.tr.position(0) + init.normal3() * double(cfg.translation.initial_sigma_position)).template cast<S>(),
                 (feed.tr.velocity(0) + init.normal3() * double(cfg.translation.initial_sigma_velocity)).template cast<S>());
  const int n = int(seconds / feed.dt + 0.5);
  long beyond = 0, axes = 0;
  for (int k = 1; k <= n; ++k) {
    const double t = k * feed.dt;
    auto imu = feed.imu<S>(k);
    if (h.imu(t, imu)) est.push(imu);
    if (k % 10 == 0) {
      auto inc = feed.inclinometer<S>(t);
      auto cmp = feed.compass<S>(t);
      if (h.inclinometer(t, inc)) est.push(inc);
      if (h.compass(t, cmp)) est.push(cmp);
    }
    if (k % 100 == 0) {
      auto g = feed.gps<S>(t);
      if (h.gps(t, g)) est.push(g);
    }
    const auto& e = est.step(SensorFeed::us(t));
    ++res.steps;
    if (!invariants_hold(est)) ++res.invariant_failures;
    h.after_step(t, est);
    if (k % 10 != 0 || t <= warmup || h.excused(t) || e.mode != EstimatorMode::navigating) continue;
    Eigen::Matrix<double, 6, 1> da, dt;
    da.head<3>() = feed.tr.attitude(t).small_angle_from(e.attitude.template cast<double>());
    da.tail<3>() = feed.bias - e.gyro_bias.template cast<double>();
    dt.head<3>() = e.position.template cast<double>() - feed.tr.position(t);
    dt.tail<3>() = e.velocity.template cast<double>() - feed.tr.velocity(t);
    const Eigen::Matrix<double, 6, 6> Pa = est.attitude_filter().covariance().template cast<double>();
    const Eigen::Matrix<double, 6, 6> Pt = est.translation_filter().covariance().template cast<double>();
    const double na = da.dot(Pa.ldlt().solve(da)), nt = dt.dot(Pt.ldlt().solve(dt));
    res.max_nees_attitude = std::max(res.max_nees_attitude, na);
    res.max_nees_translation = std::max(res.max_nees_translation, nt);
    if (na > res.nees_bound || nt > res.nees_bound) ++res.nees_over;
    for (int i = 0; i < 6; ++i) {
      beyond += std::abs(da(i)) > 3 * std::sqrt(Pa(i, i));
      beyond += std::abs(dt(i)) > 3 * std::sqrt(Pt(i, i));
    }
    axes += 12;
    ++res.checks;
  }
  res.frac_3sigma = axes ? double(beyond) / double(axes) : 0;
  return res;
}

inline void print(const char* what, const FlightResult& r) {
  std::printf("%s: %ld checks, max NEES attitude %.2f translation %.2f (bound %.1f), beyond 3 sigma %.3f %%\n", what,
              r.checks, r.max_nees_attitude, r.max_nees_translation, r.nees_bound, 100 * r.frac_3sigma);
}

}  // namespace heliest::test

// Estimator::step() on a consistent flight (a hover turning slowly in yaw: the increments, the
// attitude sensors and the fixes agree, so no gate, timeout or reset takes a branch the real loop
// would not): one IMU step alone, one with the attitude sensors, one with a (late) GPS fix, and the
// mix of issue 15's workload (100 Hz IMU, 10 Hz inclinometers and compass, 1 Hz GPS, the fix 20 ms
// late), per IMU step; float and double; the paper's decoupled filters and the coupled inertial
// filter (docs/ins.md; it starts, aligned in flight, before the measured loop). The counters say
// that the filters were navigating and took no reset.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>

#include "heliest/estimator/estimator.hpp"

namespace {

using heliest::FilterMode;
using heliest::TimeUs;

enum Extra { kImuOnly, kAttitudeSensors, kGps, kMix };

constexpr double kYawRate = 0.05;  // rad/s, about the vertical
constexpr double kDt = 0.01;       // s
constexpr double kLatitude = 0.6;  // rad
constexpr long kCycle = 100;       // steps: one second of flight, the mix's period

// The hover: yaw psi(t) = kYawRate t; the gyros also read the Earth's rate in the coupled mode (its
// navigation frame turns with the Earth), and the accelerometers the gravity that mode models.
template <typename S>
struct Hover {
  FilterMode mode;
  double gravity;

  explicit Hover(FilterMode m)
      : mode(m), gravity(m == FilterMode::coupled ? heliest::ins::normal_gravity(kLatitude, 0.0) : heliest::g0) {}

  heliest::ImuSample<S> imu(TimeUs t) const {
    const double tm = double(t - 5000) * 1e-6;  // the interval's midpoint
    Eigen::Vector3d earth = Eigen::Vector3d::Zero();
    if (mode == FilterMode::coupled) {
      const double w = heliest::ins::Wgs84::omega, c = std::cos(kYawRate * tm), s = std::sin(kYawRate * tm);
      const Eigen::Vector3d nav(w * std::cos(kLatitude), 0.0, -w * std::sin(kLatitude));
      earth = Eigen::Vector3d(c * nav.x() + s * nav.y(), -s * nav.x() + c * nav.y(), nav.z());
    }
    heliest::ImuSample<S> m;
    m.time_us = t;
    m.dt = S(kDt);
    m.delta_theta = ((Eigen::Vector3d(0.0, 0.0, kYawRate) + earth) * kDt).cast<S>();
    m.delta_velocity = heliest::Vector3<S>(S(0), S(0), S(-gravity * kDt));
    return m;
  }
  heliest::CompassSample<S> compass(TimeUs t) const {
    return {t, S(std::remainder(kYawRate * double(t) * 1e-6, 2.0 * M_PI))};
  }
  heliest::GpsSample<S> gps(TimeUs t) const {
    heliest::GpsSample<S> g;
    g.time_us = t;
    g.velocity_sigma = S(0.1);
    return g;
  }
};

template <typename S>
heliest::EstimatorConfig<S> bench_config(FilterMode mode) {
  heliest::EstimatorConfig<S> cfg;
  cfg.filter = mode;
  cfg.coupled.nav.latitude = S(kLatitude);
  cfg.timeout_periods = 1000000;  // a benchmark of IMU steps alone runs long without the other sensors
  return cfg;
}

// One step of the flight at t: which sensors arrive with it is the benchmark's kind.
template <typename S>
void push(heliest::Estimator<S>& est, const Hover<S>& h, TimeUs t, Extra extra) {
  est.push(h.imu(t));
  const bool attitude = extra == kAttitudeSensors || (extra == kMix && t % 100000 == 0);
  const bool gps = extra == kGps || (extra == kMix && t % 1000000 == 20000);
  if (attitude) {
    est.push(heliest::InclinometerSample<S>{t, S(0), S(0)});
    est.push(h.compass(t));
  }
  if (gps) est.push(h.gps(t - 20000));
}

// The estimator after 3 s of the mix: aligned, started, a few fixes in. Returns the time reached.
template <typename S>
TimeUs warm_up(heliest::Estimator<S>& est, const Hover<S>& h) {
  est.initialise(heliest::Quaternion<S>(), heliest::Vector3<S>::Zero());
  TimeUs t = 0;
  while (t < 3000000) {
    t += 10000;
    push(est, h, t, kMix);
    est.step(t);
  }
  return t;
}

template <typename S, Extra extra, FilterMode mode>
void Step(benchmark::State& state) {
  const Hover<S> h(mode);
  const auto cfg = bench_config<S>(mode);
  // Every kCycle steps (one second of flight) the estimator starts again from the warmed-up state,
  // outside the timing (the Estimator owns lock-free rings, so it is rebuilt and warmed again rather
  // than copied): each timed step is one of the same second's steps, and the figure does not depend on
  // how many iterations the library chooses. Left to run, the IMU-only and GPS-only kinds drift into
  // states a real loop never reaches (a covariance grown for hours without a fix, or shrunk by a fix
  // every step), and their time per step changed by 40 % with the run's length. The pause and resume
  // add about 1/kCycle of their two clock reads to a step.
  std::optional<heliest::Estimator<S>> est(std::in_place, cfg);
  TimeUs t = warm_up(*est, h);
  const auto count = [](const heliest::Estimate<S>& e) {
    return e.reinitialisations + e.attitude_resets + e.translation_resets;
  };
  long steps = 0, resets = 0, base = count(est->estimate());
  bool navigating = true;
  const auto tally = [&] {  // the cycle's verdict: still navigating, its resets
    navigating = navigating && est->estimate().mode == heliest::EstimatorMode::navigating;
    resets += count(est->estimate()) - base;
  };
  for (auto _ : state) {
    t += 10000;
    push(*est, h, t, extra);
    benchmark::DoNotOptimize(est->step(t));
    if (++steps % kCycle == 0) {
      state.PauseTiming();
      tally();
      est.emplace(cfg);
      t = warm_up(*est, h);
      base = count(est->estimate());
      state.ResumeTiming();
    }
  }
  tally();
  state.counters["navigating"] = navigating ? 1 : 0;
  state.counters["resets"] = double(resets);
}

#define HELIEST_BENCH_STEPS(mode)                                                     \
  BENCHMARK_TEMPLATE(Step, double, kImuOnly, mode);                                   \
  BENCHMARK_TEMPLATE(Step, float, kImuOnly, mode);                                    \
  BENCHMARK_TEMPLATE(Step, double, kAttitudeSensors, mode);                           \
  BENCHMARK_TEMPLATE(Step, float, kAttitudeSensors, mode);                            \
  BENCHMARK_TEMPLATE(Step, double, kGps, mode);                                       \
  BENCHMARK_TEMPLATE(Step, float, kGps, mode);                                        \
  BENCHMARK_TEMPLATE(Step, double, kMix, mode);                                       \
  BENCHMARK_TEMPLATE(Step, float, kMix, mode)

HELIEST_BENCH_STEPS(FilterMode::decoupled);
HELIEST_BENCH_STEPS(FilterMode::coupled);

}  // namespace

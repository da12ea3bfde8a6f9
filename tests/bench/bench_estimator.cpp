// Estimator::step() on a consistent flight (a hover turning slowly in yaw: the increments, the
// attitude sensors and the fixes agree, so no gate, timeout or reset takes a branch the real loop
// would not): one IMU step alone, one with the attitude sensors, one with a (late) GPS fix, and the
// mix of issue 15's workload (100 Hz IMU, 10 Hz inclinometers and compass, 1 Hz GPS, the fix 20 ms
// late), per IMU step; float and double; the paper's decoupled filters and the coupled inertial
// filter (docs/ins.md; it starts, aligned in flight, before the measured loop). The counters say
// that the filters were navigating and took no reset.
#include <benchmark/benchmark.h>

#include <cmath>

#include "heliest/estimator/estimator.hpp"

namespace {

using heliest::FilterMode;
using heliest::TimeUs;

enum Extra { kImuOnly, kAttitudeSensors, kGps, kMix };

constexpr double kYawRate = 0.05;  // rad/s, about the vertical
constexpr double kDt = 0.01;       // s
constexpr double kLatitude = 0.6;  // rad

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
heliest::Estimator<S> ready_estimator(FilterMode mode) {
  heliest::EstimatorConfig<S> cfg;
  cfg.filter = mode;
  cfg.coupled.nav.latitude = S(kLatitude);
  cfg.timeout_periods = 1000000;  // a benchmark of IMU steps alone runs long without the other sensors
  return heliest::Estimator<S>(cfg);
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

template <typename S, Extra extra, FilterMode mode>
void Step(benchmark::State& state) {
  const Hover<S> h(mode);
  auto est = ready_estimator<S>(mode);
  est.initialise(heliest::Quaternion<S>(), heliest::Vector3<S>::Zero());
  TimeUs t = 0;
  for (; t < 3000000;) {  // 3 s of the mix: aligned, started, a few fixes in
    t += 10000;
    push(est, h, t, kMix);
    est.step(t);
  }
  const auto before = est.estimate();
  for (auto _ : state) {
    t += 10000;
    push(est, h, t, extra);
    benchmark::DoNotOptimize(est.step(t));
  }
  const auto& e = est.estimate();
  state.counters["navigating"] = e.mode == heliest::EstimatorMode::navigating ? 1 : 0;
  state.counters["resets"] = double(e.reinitialisations + e.attitude_resets + e.translation_resets -
                                    before.reinitialisations - before.attitude_resets - before.translation_resets);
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

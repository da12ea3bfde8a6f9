// Estimator::step(): one IMU step alone, with the attitude sensors, with a GPS fix; float and double.
#include <benchmark/benchmark.h>

#include <cmath>

#include "heliest/estimator/estimator.hpp"

namespace {

enum Extra { kImuOnly, kAttitudeSensors, kGps };

template <typename S, Extra extra>
void Step(benchmark::State& state) {
  heliest::EstimatorConfig<S> cfg;
  cfg.attitude.gate_compass = cfg.attitude.gate_inclinometer = cfg.translation.gate_gps = S(0);
  heliest::Estimator<S> est(cfg);
  est.initialise(heliest::Quaternion<S>(), heliest::Vector3<S>::Zero());
  heliest::TimeUs t = 0;
  heliest::ImuSample<S> imu;
  imu.dt = S(0.01);
  imu.delta_theta = heliest::Vector3<S>(S(1e-3), S(-2e-3), S(5e-4));
  imu.delta_velocity = heliest::Vector3<S>(S(0.001), S(0.0), S(-heliest::g0 * 0.01));
  for (auto _ : state) {
    t += 10000;
    imu.time_us = t;
    est.push(imu);
    if (extra == kAttitudeSensors) {
      est.push(heliest::InclinometerSample<S>{t, S(0), S(0)});
      est.push(heliest::CompassSample<S>{t, S(0)});
    }
    if (extra == kGps) est.push(heliest::GpsSample<S>{t - 2000, heliest::Vector3<S>::Zero(), S(0)});
    benchmark::DoNotOptimize(est.step(t));
  }
}

BENCHMARK_TEMPLATE(Step, double, kImuOnly);
BENCHMARK_TEMPLATE(Step, float, kImuOnly);
BENCHMARK_TEMPLATE(Step, double, kAttitudeSensors);
BENCHMARK_TEMPLATE(Step, float, kAttitudeSensors);
BENCHMARK_TEMPLATE(Step, double, kGps);
BENCHMARK_TEMPLATE(Step, float, kGps);

}  // namespace

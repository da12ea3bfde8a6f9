// AttitudeFilter: propagate (rates and delta-theta increments) and each update, float and double;
// and issue 15's workload for the filter alone, per IMU sample (Workload).
#include <benchmark/benchmark.h>

#include <cmath>

#include "heliest/attitude/attitude_filter.hpp"

namespace {

template <typename S>
heliest::AttitudeFilter<S> ready_filter() {
  heliest::AttitudeFilter<S> f;
  f.initialise(heliest::Quaternion<S>::from_rotation_vector(heliest::Vector3<S>(S(0.1), S(-0.2), S(0.3))));
  return f;
}

// Rates that vary a little from call to call, so no branch is taken for free.
template <typename S>
heliest::Vector3<S> rate(int i) {
  return heliest::Vector3<S>(S(0.1) + S(1e-4) * S(i & 15), S(-0.2), S(0.3));
}

template <typename S>
void Propagate(benchmark::State& state) {
  auto f = ready_filter<S>();
  int i = 0;
  for (auto _ : state) {
    f.propagate(rate<S>(++i), S(0.01));
    benchmark::DoNotOptimize(f.covariance().data());
  }
}

template <typename S>
void PropagateIncrement(benchmark::State& state) {
  auto f = ready_filter<S>();
  int i = 0;
  for (auto _ : state) {
    f.propagate_increment(rate<S>(++i) * S(0.01), S(0.01));
    benchmark::DoNotOptimize(f.covariance().data());
  }
}

// Updates alternate with a propagation so the covariance does not collapse to a fixed point; the
// figure reported is for the pair, the propagation's own figure is above.
template <typename S>
void PropagateAndInclinometers(benchmark::State& state) {
  auto f = ready_filter<S>();
  int i = 0;
  for (auto _ : state) {
    f.propagate(rate<S>(++i), S(0.01));
    auto r = f.update_inclinometers(S(0.1), S(-0.2));
    benchmark::DoNotOptimize(r);
  }
}

template <typename S>
void PropagateAndCompass(benchmark::State& state) {
  auto f = ready_filter<S>();
  int i = 0;
  for (auto _ : state) {
    f.propagate(rate<S>(++i), S(0.01));
    auto r = f.update_compass(S(0.3));
    benchmark::DoNotOptimize(r);
  }
}

template <typename S>
void PropagateAndAttitude(benchmark::State& state) {
  auto f = ready_filter<S>();
  const auto q = heliest::Quaternion<S>::from_rotation_vector(heliest::Vector3<S>(S(0.1), S(-0.2), S(0.3)));
  int i = 0;
  for (auto _ : state) {
    f.propagate(rate<S>(++i), S(0.01));
    auto r = f.update_attitude(q);
    benchmark::DoNotOptimize(r);
  }
}

// Issue 15's workload for the attitude filter alone, per IMU sample: a propagation at 100 Hz and,
// with every tenth, the inclinometer and compass updates (10 Hz), on the hover of bench_estimator.cpp
// (level, turning at kHoverYawRate about the vertical: the rates, the inclinometers and the compass
// agree, so no gate rejects). The peers of docs/performance.md get the same hover
// (tools/heliest_tools/peer_timing.py). Counter "rejected": updates the gates rejected (0 on this flight).
constexpr double kHoverYawRate = 0.05;  // rad/s

template <typename S>
void Workload(benchmark::State& state) {
  heliest::AttitudeFilter<S> f;
  f.initialise(heliest::Quaternion<S>());
  const heliest::Vector3<S> w(S(0), S(0), S(kHoverYawRate));
  long k = 0;
  double rejected = 0;
  for (auto _ : state) {
    ++k;
    f.propagate(w, S(0.01));
    if (k % 10 == 0) {
      const auto ri = f.update_inclinometers(S(0), S(0));
      const auto rc = f.update_compass(S(std::remainder(kHoverYawRate * 0.01 * double(k), 2.0 * M_PI)));
      rejected += double(!ri.accepted()) + double(!rc.accepted());
    }
    benchmark::DoNotOptimize(f.quaternion().coeffs().data());
  }
  state.counters["rejected"] = rejected;
}

BENCHMARK_TEMPLATE(Propagate, double);
BENCHMARK_TEMPLATE(Propagate, float);
BENCHMARK_TEMPLATE(PropagateIncrement, double);
BENCHMARK_TEMPLATE(PropagateIncrement, float);
BENCHMARK_TEMPLATE(PropagateAndInclinometers, double);
BENCHMARK_TEMPLATE(PropagateAndInclinometers, float);
BENCHMARK_TEMPLATE(PropagateAndCompass, double);
BENCHMARK_TEMPLATE(PropagateAndCompass, float);
BENCHMARK_TEMPLATE(PropagateAndAttitude, double);
BENCHMARK_TEMPLATE(PropagateAndAttitude, float);
BENCHMARK_TEMPLATE(Workload, double);
BENCHMARK_TEMPLATE(Workload, float);

}  // namespace

// The coupled inertial filter (docs/ins.md): one IMU step (strapdown, Phi, Q_d, the covariance), its
// parts alone (Phi, eqs. I8-I12; Q_d, eq. I14; the strapdown step, eqs. 10, I5, I6; the covariance
// propagation by Phi's blocks, eq. I13, against the dense 15 x 15 product), and a step with a GPS
// position and velocity fix; float and double.
#include <benchmark/benchmark.h>

#include "heliest/ins/ins_filter.hpp"

namespace {

template <typename S>
heliest::InsFilter<S> ready_filter() {
  heliest::InsFilterConfig<S> cfg;
  cfg.nav.latitude = S(0.6);
  cfg.lever_arm = heliest::Vector3<S>(S(0.5), S(0), S(-0.8));
  heliest::InsFilter<S> f(cfg);
  heliest::ins::NominalState<S> x;
  x.q = heliest::Quaternion<S>::from_rotation_vector(heliest::Vector3<S>(S(0.1), S(-0.2), S(0.3)));
  f.initialise(x);
  return f;
}

// Increments that vary a little from call to call, so no branch is taken for free.
template <typename S>
heliest::Vector3<S> dtheta(int i) {
  return heliest::Vector3<S>(S(1e-3) + S(1e-6) * S(i & 15), S(-2e-3), S(3e-3));
}
template <typename S>
heliest::Vector3<S> dvel(int i) {
  return heliest::Vector3<S>(S(0.01), S(-0.005) + S(1e-5) * S(i & 7), S(-0.0981));
}

template <typename S>
void Step(benchmark::State& state) {
  auto f = ready_filter<S>();
  int i = 0;
  for (auto _ : state) {
    ++i;
    f.propagate(dtheta<S>(i), dvel<S>(i), S(0.01));
    benchmark::DoNotOptimize(f.covariance().data());
  }
}

template <typename S>
heliest::ins::StepLinearisation<S> linearisation() {
  heliest::ins::StepLinearisation<S> s;
  s.w = heliest::Vector3<S>(S(0.1), S(-0.2), S(0.3));
  s.f = heliest::Vector3<S>(S(1), S(-0.5), S(-9.81));
  s.earth_rate = heliest::Vector3<S>(S(6e-5), S(0), S(-4e-5));
  s.gradient = heliest::Vector3<S>(S(-1.5e-6), S(-1.5e-6), S(3e-6));
  s.dt = S(0.01);
  return s;
}

template <typename S>
heliest::ins::Matrix15<S> some_covariance() {
  heliest::ins::Matrix15<S> L = heliest::ins::Matrix15<S>::Random();
  return L * L.transpose() + heliest::ins::Matrix15<S>::Identity();
}

template <typename S>
heliest::ins::ImuNoise<S> imu_noise() {
  heliest::ins::ImuNoise<S> n;
  n.sigma_r = S(2e-3);
  n.sigma_w = S(3e-4);
  n.sigma_q = S(0.08);
  n.sigma_ab = S(2e-3);
  return n;
}

// The step's parts, the rate varying a little from call to call as in Step. Phi and Q_d each with
// their rotation series (the step computes it once for both).
template <typename S, typename Body>
void with_varying_rate(benchmark::State& state, Body body) {
  auto s = linearisation<S>();
  int i = 0;
  for (auto _ : state) {
    ++i;
    s.w.x() = S(0.1) + S(1e-4) * S(i & 15);
    body(s);
  }
}

template <typename S>
void Transition(benchmark::State& state) {
  with_varying_rate<S>(state, [](const heliest::ins::StepLinearisation<S>& s) {
    auto T = heliest::ins::ins_transition(s);
    benchmark::DoNotOptimize(T);
  });
}

template <typename S>
void ProcessNoise(benchmark::State& state) {
  const auto n = imu_noise<S>();
  with_varying_rate<S>(state, [&n](const heliest::ins::StepLinearisation<S>& s) {
    auto Q = heliest::ins::ins_process_noise_blocks(s, n);
    benchmark::DoNotOptimize(Q);
  });
}

template <typename S>
void Nominal(benchmark::State& state) {
  heliest::ins::NavFrame<S> nav;
  nav.latitude = S(0.6);
  heliest::ins::NominalState<S> x;
  x.q = heliest::Quaternion<S>::from_rotation_vector(heliest::Vector3<S>(S(0.1), S(-0.2), S(0.3)));
  heliest::ins::StrapdownStep<S> st;
  st.dt = S(0.01);
  st.dtheta_prev = dtheta<S>(0);
  st.dv_prev = dvel<S>(0);
  int i = 0;
  for (auto _ : state) {
    ++i;
    st.dtheta = dtheta<S>(i);
    st.dv = dvel<S>(i);
    st.w_start = st.w_end = st.dtheta / st.dt;
    heliest::ins::propagate_nominal(x, st, nav);
    benchmark::DoNotOptimize(x);
  }
}

// Eq. I13 with the filter's Q_d.
template <typename S>
void CovarianceByBlocks(benchmark::State& state) {
  const auto lin = linearisation<S>();
  const auto T = heliest::ins::ins_transition(lin);
  const auto Q = heliest::ins::ins_process_noise_blocks(lin, imu_noise<S>());
  heliest::ins::Matrix15<S> P = some_covariance<S>();
  for (auto _ : state) {
    P = heliest::ins::propagate_covariance(T, P, Q) * S(0.5);  // scaled: the figures stay finite
    benchmark::DoNotOptimize(P.data());
  }
}

template <typename S>
void CovarianceDense(benchmark::State& state) {
  const auto lin = linearisation<S>();
  const heliest::ins::Matrix15<S> Phi = heliest::ins::ins_transition(lin).dense();
  const heliest::ins::Matrix15<S> Q = heliest::ins::ins_process_noise(lin, imu_noise<S>());
  heliest::ins::Matrix15<S> P = some_covariance<S>();
  for (auto _ : state) {
    heliest::ins::Matrix15<S> N = Phi * P * Phi.transpose() + Q;
    P = heliest::symmetric_part(N) * S(0.5);
    benchmark::DoNotOptimize(P.data());
  }
}

// A step and a fix, alternating, so the covariance does not collapse to a fixed point.
template <typename S>
void StepAndGps(benchmark::State& state) {
  auto f = ready_filter<S>();
  int i = 0;
  for (auto _ : state) {
    ++i;
    f.propagate(dtheta<S>(i), dvel<S>(i), S(0.01));
    auto r = f.update_gps_position(heliest::Vector3<S>(S(0.5), S(0), S(-0.8)));
    auto v = f.update_gps_velocity(heliest::Vector3<S>::Zero());
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(v);
  }
}

BENCHMARK_TEMPLATE(Step, double);
BENCHMARK_TEMPLATE(Step, float);
BENCHMARK_TEMPLATE(Transition, double);
BENCHMARK_TEMPLATE(Transition, float);
BENCHMARK_TEMPLATE(ProcessNoise, double);
BENCHMARK_TEMPLATE(ProcessNoise, float);
BENCHMARK_TEMPLATE(Nominal, double);
BENCHMARK_TEMPLATE(Nominal, float);
BENCHMARK_TEMPLATE(CovarianceByBlocks, double);
BENCHMARK_TEMPLATE(CovarianceByBlocks, float);
BENCHMARK_TEMPLATE(CovarianceDense, double);
BENCHMARK_TEMPLATE(CovarianceDense, float);
BENCHMARK_TEMPLATE(StepAndGps, double);
BENCHMARK_TEMPLATE(StepAndGps, float);

}  // namespace

// Quaternion propagation (eq. 10) against exact rotations and a fine-step RK4 reference.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include <Eigen/Geometry>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/attitude/propagation.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using heliest::test::Rng;
using Rate = std::function<Eigen::Vector3d(double)>;

// Fine RK4 of qdot = 1/2 Omega(w(t)) q over [0, T]: the reference solution.
Eigen::Vector4d reference(const Eigen::Vector4d& q0, const Rate& w, double T, int steps) {
  Eigen::Vector4d q = q0;
  const double h = T / steps;
  auto f = [&](double t, const Eigen::Vector4d& x) -> Eigen::Vector4d { return 0.5 * heliest::Omega(w(t)) * x; };
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const Eigen::Vector4d k1 = f(t, q), k2 = f(t + h / 2, q + h / 2 * k1), k3 = f(t + h / 2, q + h / 2 * k2),
                          k4 = f(t + h, q + h * k3);
    q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return q.normalized();
}

template <bool SecondOrder>
double error_with_step(const Rate& w, double T, double dt) {
  heliest::Quaternion<double> q;
  const int n = int(T / dt + 0.5);
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d a = w((k - 1) * dt), b = w(k * dt);
    q = SecondOrder ? heliest::propagate_quaternion(q, a, b, dt) : heliest::propagate_quaternion_first_order(q, a, b, dt);
  }
  const heliest::Quaternion<double> ref(reference(Eigen::Vector4d(0, 0, 0, 1), w, T, int(T * 10000)));
  return q.angle_to(ref);
}

template <typename Scalar>
class Propagation : public ::testing::Test {};
TYPED_TEST_SUITE(Propagation, heliest::test::Scalars, heliest::test::ScalarNames);

TYPED_TEST(Propagation, ExactForConstantRate) {
  using S = TypeParam;
  Rng rng(11);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d w = rng.unit3() * rng.uniform(0, 35);
    const double dt = 0.01;
    heliest::Quaternion<S> q;
    for (int k = 0; k < 100; ++k) q = heliest::propagate_quaternion<S>(q, w.cast<S>(), w.cast<S>(), S(dt));
    // Independent: the body turned by |w| T about w, R = AngleAxis (active), C = R^T.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(w.norm() * 1.0, w.normalized()).toRotationMatrix();
    const double tol = heliest::test::is_float<S> ? 1e-4 : 1e-11;
    EXPECT_LT(heliest::test::rel_error(q.body_to_nav(), R, 1.0), tol) << "|w| = " << w.norm();
  }
  // Zero and tiny rates stay exact (series branch).
  heliest::Quaternion<S> q;
  q = heliest::propagate_quaternion<S>(q, heliest::Vector3<S>(S(1e-9), 0, 0), heliest::Vector3<S>(S(1e-9), 0, 0), S(0.01));
  EXPECT_NEAR(double(q[0]), 0.5e-11, 1e-18);
  EXPECT_EQ(q[3], S(1));
}

// Eq. 10 as the paper writes it, with the 4 x 4 matrices (math/skew.hpp's Omega, the commutator
// of Omega(w_now) and Omega(w_prev)): the oracle of propagate_quaternion's quaternion form.
TYPED_TEST(Propagation, TheQuaternionFormIsEquationTenWithItsMatrices) {
  using S = TypeParam;
  heliest::test::Rng rng(7);
  const double tol = heliest::test::is_float<S> ? 4e-7 : 1e-15;
  for (int i = 0; i < 500; ++i) {
    const double scale = std::pow(10.0, -4.0 + 5.0 * double(i % 6) / 5.0);  // 1e-4 .. 10 rad/s
    const heliest::Vector3<S> wp = (rng.normal3() * scale).cast<S>(), wn = (rng.normal3() * scale).cast<S>();
    const S dt = S(0.01);
    const heliest::Quaternion<S> q0 = heliest::Quaternion<S>::from_rotation_vector(rng.normal3().cast<S>());
    const heliest::Matrix4<S> Op = heliest::Omega(wp), On = heliest::Omega(wn);
    const heliest::Matrix4<S> M =
        heliest::quaternion_exp_matrix<S>((wp + wn) / S(2), dt) + (On * Op - Op * On) * (dt * dt / S(48));
    const heliest::Vector4<S> want = (M * q0.coeffs()).normalized();
    const heliest::Vector4<S> got = heliest::propagate_quaternion(q0, wp, wn, dt).coeffs();
    EXPECT_LT(double((got - want).norm()), tol) << "|w| about " << scale;
  }
}

TEST(Propagation, HigherOrderForLinearRateAndTheCommutatorIsWhatMakesIt) {
  // w(t) = a + b t with a and b not parallel. Without the commutator the step misses the second
  // Magnus term and its global error falls as dt^2. With it, the truncation exp(O1) + O2 of
  // exp(O1 + O2) errs by the anticommutator of Omega(w_avg) and the commutator, which vanishes here
  // (w_avg is orthogonal to w_k x w_{k-1}), so the global error falls as fast as dt^4.
  const Eigen::Vector3d a(1.0, -0.5, 0.3), b(-0.8, 1.2, 2.0);
  const Rate w = [&](double t) -> Eigen::Vector3d { return a + b * t; };
  const double T = 1.0;
  const double e2a = error_with_step<true>(w, T, 0.02), e2b = error_with_step<true>(w, T, 0.01);
  const double e1a = error_with_step<false>(w, T, 0.02), e1b = error_with_step<false>(w, T, 0.01);
  const double order2 = std::log2(e2a / e2b), order1 = std::log2(e1a / e1b);
  std::printf("linear rate: eq. 10 order %.2f (%.3g -> %.3g rad), first-order step order %.2f (%.3g -> %.3g rad)\n",
              order2, e2a, e2b, order1, e1a, e1b);
  EXPECT_GT(order2, 3.5) << "errors " << e2a << " " << e2b;
  EXPECT_NEAR(order1, 2.0, 0.3) << "errors " << e1a << " " << e1b;
  EXPECT_LT(e2b, e1b / 50);
}

// Coning: a rate vector rotating about z at 1 Hz for 20 cycles, the motion that separates a good
// attitude integrator from a bad one.
struct Coning {
  double A = 1.0, Om = heliest::two_pi, c = 0.2;
  Eigen::Vector3d rate(double t) const { return {A * std::cos(Om * t), A * std::sin(Om * t), c}; }
  Eigen::Vector3d increment(double t0, double t1) const {  // the exact integral of rate()
    return {A / Om * (std::sin(Om * t1) - std::sin(Om * t0)), -A / Om * (std::cos(Om * t1) - std::cos(Om * t0)),
            c * (t1 - t0)};
  }
};

TEST(Propagation, CommutatorHalvesTheConingErrorOfSampledRates) {
  // From sampled rates both steps are second order; the first-order step's error is the coning drift
  // plus the drift that the trapezoid rule's error makes as it turns with the cone. The commutator
  // removes the former: measured, the error halves.
  const Coning cone;
  const Rate w = [&](double t) { return cone.rate(t); };
  for (double dt : {0.01, 0.005}) {
    const double e2 = error_with_step<true>(w, 20.0, dt), e1 = error_with_step<false>(w, 20.0, dt);
    std::printf("coning from rates, dt %.3f: error %.3g rad with eq. 10, %.3g rad without\n", dt, e2, e1);
    EXPECT_LT(e2, 0.6 * e1) << "dt = " << dt << ": with commutator " << e2 << ", without " << e1;
  }
  const double ea = error_with_step<true>(w, 20.0, 0.01), eb = error_with_step<true>(w, 20.0, 0.005);
  EXPECT_NEAR(std::log2(ea / eb), 2.0, 0.3);
}

TEST(Propagation, IncrementsWithCommutatorRemoveConingError) {
  // From exact delta-theta increments (what a C-MIGITS sends) there is no trapezoid error: the
  // first-order step exp(1/2 Omega(dtheta/dt) dt) is left with the whole coning drift, and the
  // filter's increment path (eq. 10 with end-point rates from neighbouring increments) removes it.
  const Coning cone;
  const Rate w = [&](double t) { return cone.rate(t); };
  const double T = 20.0, dt = 0.01;
  const heliest::Quaternion<double> ref(reference(Eigen::Vector4d(0, 0, 0, 1), w, T, int(T * 10000)));
  heliest::AttitudeFilter<double> f;
  f.initialise(heliest::Quaternion<double>());
  heliest::Quaternion<double> q1;
  for (int k = 1; k <= int(T / dt + 0.5); ++k) {
    const Eigen::Vector3d inc = cone.increment((k - 1) * dt, k * dt);
    ASSERT_EQ(f.propagate_increment(inc, dt), heliest::Status::ok);
    q1 = heliest::Quaternion<double>(heliest::quaternion_exp_matrix<double>(inc / dt, dt) * q1.coeffs()).normalized();
  }
  const double e2 = f.quaternion().angle_to(ref), e1 = q1.angle_to(ref);
  std::printf("coning from increments, 20 s: error %.3g rad with eq. 10, %.3g rad without\n", e2, e1);
  EXPECT_LT(e2, e1 / 20) << "with commutator " << e2 << ", without " << e1;
}

TYPED_TEST(Propagation, IncrementFormIntegratesTheMeasuredIncrements) {
  // The filter's delta-theta path: exact increments of a linear rate (the integral, in closed form)
  // must reproduce the reference like the rate path does, to third order.
  using S = TypeParam;
  const Eigen::Vector3d a(0.7, -0.2, 0.4), b(-0.5, 0.9, 1.5);
  const Rate w = [&](double t) -> Eigen::Vector3d { return a + b * t; };
  auto run = [&](double dt) {
    heliest::AttitudeFilterConfig<S> cfg;
    heliest::AttitudeFilter<S> f(cfg);
    f.initialise(heliest::Quaternion<S>());
    const int n = int(1.0 / dt + 0.5);
    for (int k = 1; k <= n; ++k) {
      const double t0 = (k - 1) * dt, t1 = k * dt;
      const Eigen::Vector3d inc = a * (t1 - t0) + b * (t1 * t1 - t0 * t0) / 2;
      EXPECT_EQ(f.propagate_increment(inc.cast<S>(), S(dt)), heliest::Status::ok);
    }
    const heliest::Quaternion<double> ref(reference(Eigen::Vector4d(0, 0, 0, 1), w, 1.0, 20000));
    return double(f.quaternion().template cast<double>().angle_to(ref));
  };
  if constexpr (!heliest::test::is_float<S>) {
    const double e1 = run(0.02), e2 = run(0.01);
    // The first step has no neighbour and is first order; thereafter third order. Overall >= 2.
    EXPECT_GT(std::log2(e1 / e2), 1.9) << e1 << " " << e2;
    EXPECT_LT(e2, 1e-5);
  } else {
    EXPECT_LT(run(0.01), 2e-4);
  }
}

}  // namespace
}  // namespace heliest::test

// The GPS gate (a 20 m jump is rejected and counted, in both modes, without locking the filter out)
// and bad input: every bad sample gets its status, is counted, and leaves the state bit for bit as
// it was (checked against a twin filter that never saw it).

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "heliest/translation/translation_filter.hpp"
#include "support.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {


template <typename S>
struct Fixture {
  using V3 = heliest::Vector3<S>;
  using M3 = heliest::Matrix3<S>;
  static V3 hover() { return V3(S(0), S(0), S(-heliest::g0)); }
  static M3 level() { return M3::Identity(); }
};

template <typename S>
void expect_same_state(const heliest::TranslationFilter<S>& a, const heliest::TranslationFilter<S>& b) {
  EXPECT_TRUE(a.position() == b.position());
  EXPECT_TRUE(a.velocity() == b.velocity());
  EXPECT_TRUE(a.covariance() == b.covariance());
  EXPECT_TRUE(a.acceleration() == b.acceleration());
}

/// A filter hovering at the origin for 10 s with exact fixes once a second.
template <typename S>
heliest::TranslationFilter<S> settled_filter(bool fixed_gain, S gate = S(-1)) {
  using F = Fixture<S>;
  heliest::TranslationFilterConfig<S> cfg;
  cfg.fixed_gain = fixed_gain;
  if (gate >= S(0)) cfg.gate_gps = gate;
  heliest::TranslationFilter<S> f(cfg);
  EXPECT_EQ(f.initialise(typename F::V3(S(0), S(0), S(-10))), Status::ok);
  for (int fix = 0; fix < 10; ++fix) {
    for (int i = 0; i < 100; ++i) EXPECT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::ok);
    EXPECT_TRUE(f.update_gps(typename F::V3(S(0), S(0), S(-10))).accepted());
  }
  return f;
}

template <typename Scalar>
class Gate : public ::testing::Test {};
TYPED_TEST_SUITE(Gate, Scalars);

TYPED_TEST(Gate, RejectsTwentyMetreJumpAndCountsIt) {
  using S = TypeParam;
  using F = Fixture<S>;
  for (const bool fixed_gain : {false, true}) {
    auto f = settled_filter<S>(fixed_gain);
    for (int i = 0; i < 100; ++i) ASSERT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::ok);
    const auto before = f;
    const double S_expected = double(f.covariance()(0, 0)) + 0.07 * 0.07;  // H P H^T + R, north axis
    const auto r = f.update_gps(typename F::V3(S(20), S(0), S(-10)));
    EXPECT_EQ(r.status, Status::rejected_by_gate);
    EXPECT_EQ(f.counters().gps.gated, 1u);
    EXPECT_EQ(f.counters().gps.accepted, 10u);
    EXPECT_NEAR(double(r.innovation(0)), 20.0, 1e-3);
    EXPECT_NEAR(double(r.nis), 400.0 / S_expected, 1e-3 * 400.0 / S_expected);
    EXPECT_GT(double(r.nis), double(f.config().gate_gps));
    expect_same_state(f, before);
    // The filter is not locked out: the next good fixes are fused.
    for (int fix = 0; fix < 3; ++fix) {
      for (int i = 0; i < 100; ++i) ASSERT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::ok);
      EXPECT_TRUE(f.update_gps(typename F::V3(S(0), S(0), S(-10))).accepted()) << "fixed gain " << fixed_gain;
    }
    EXPECT_EQ(f.counters().gps.accepted, 13u);
  }
}

TYPED_TEST(Gate, DisabledGateAcceptsTheJump) {
  using S = TypeParam;
  using F = Fixture<S>;
  auto f = settled_filter<S>(false, S(0));
  for (int i = 0; i < 100; ++i) ASSERT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::ok);
  const double P00 = double(f.covariance()(0, 0));
  const auto r = f.update_gps(typename F::V3(S(20), S(0), S(-10)));
  EXPECT_EQ(r.status, Status::ok);
  // eq. 14 on the north axis (decoupled from the others here): K = P00 / (P00 + sigma^2).
  EXPECT_NEAR(double(f.position()(0)), 20.0 * P00 / (P00 + 0.07 * 0.07), 1e-4);
  EXPECT_EQ(f.counters().gps.gated, 0u);
}

TYPED_TEST(Gate, FixedGainCovarianceGrowsOverAMissedFix) {
  using S = TypeParam;
  using F = Fixture<S>;
  auto f = settled_filter<S>(true);
  const auto& ss = f.steady_state();
  // Oracle: the steady-state posterior carried over two periods by explicit matrix products.
  Eigen::Matrix2d Phi, Qk;
  const double tau = 2.0, q = 0.05 * 0.05;
  Phi << 1, tau, 0, 1;
  Qk << q * tau * tau * tau / 3, q * tau * tau / 2, q * tau * tau / 2, q * tau;
  const Eigen::Matrix2d expected = Phi * ss.P_posterior.template cast<double>() * Phi.transpose() + Qk;
  for (int i = 0; i < 200; ++i) ASSERT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::ok);
  const double tol = 1e-4 * expected.cwiseAbs().maxCoeff();
  EXPECT_NEAR(double(f.covariance()(0, 0)), expected(0, 0), tol);
  EXPECT_NEAR(double(f.covariance()(1, 4)), expected(0, 1), tol);
  EXPECT_NEAR(double(f.covariance()(5, 5)), expected(1, 1), tol);
  EXPECT_EQ(double(f.covariance()(0, 1)), 0.0);
  // And one period after a fix it is the steady prior, as the doubling solution says.
  ASSERT_TRUE(f.update_gps(typename F::V3(S(0), S(0), S(-10))).accepted());
  for (int i = 0; i < 100; ++i) ASSERT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::ok);
  EXPECT_NEAR(double(f.covariance()(2, 2)), double(ss.P_prior(0, 0)), 1e-4 * double(ss.P_prior(0, 0)));
}

template <typename Scalar>
class BadInput : public ::testing::Test {};
TYPED_TEST_SUITE(BadInput, Scalars);

TYPED_TEST(BadInput, PropagationRejectsAndLeavesStateUntouched) {
  using S = TypeParam;
  using F = Fixture<S>;
  using V3 = typename F::V3;
  using M3 = typename F::M3;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  M3 C_nan = F::level();
  C_nan(1, 2) = nan;
  const M3 C_scaled = F::level() * S(1.01);
  M3 C_reflect = F::level();
  C_reflect(2, 2) = S(-1);
  const V3 f_nan(S(0), nan, S(-9.8)), f_inf(inf, S(0), S(-9.8)), f_absurd(S(0), S(0), S(-300));
  struct Case {
    const char* what;
    V3 value;
    M3 C;
    S dt;
    Status expected;
  };
  const Case cases[] = {
      {"dt = 0", F::hover(), F::level(), S(0), Status::bad_dt},
      {"dt < 0", F::hover(), F::level(), S(-0.01), Status::bad_dt},
      {"dt NaN", F::hover(), F::level(), nan, Status::bad_dt},
      {"dt > max", F::hover(), F::level(), S(1.5), Status::bad_dt},
      {"f NaN", f_nan, F::level(), S(0.01), Status::non_finite_input},
      {"f Inf", f_inf, F::level(), S(0.01), Status::non_finite_input},
      {"C NaN", F::hover(), C_nan, S(0.01), Status::non_finite_input},
      {"C scaled", F::hover(), C_scaled, S(0.01), heliest::Status::not_rotation_matrix},
      {"C reflection", F::hover(), C_reflect, S(0.01), heliest::Status::not_rotation_matrix},
      {"|f| absurd", f_absurd, F::level(), S(0.01), heliest::Status::specific_force_out_of_range},
  };
  for (const bool increment : {false, true}) {
    auto f = settled_filter<S>(false);
    auto twin = f;
    std::uint32_t rejected = 0;
    for (const Case& c : cases) {
      // An increment is the force times dt: scale so that the same case means the same thing.
      const V3 value = increment ? V3(c.value * S(0.01)) : c.value;
      const Status s = increment ? f.propagate_increment(value, c.C, c.dt) : f.propagate(value, c.C, c.dt);
      EXPECT_EQ(s, c.expected) << c.what << (increment ? " (increment)" : "") << ": " << heliest::to_string(s);
      EXPECT_EQ(f.counters().rejected_propagations, ++rejected) << c.what;
      expect_same_state(f, twin);
    }
    EXPECT_EQ(f.counters().propagations, twin.counters().propagations);
    // Going on: identical to the twin that never saw the bad samples.
    const V3 accel(S(0.3), S(-0.2), S(-9.7));
    for (int i = 0; i < 50; ++i) {
      if (increment) {
        ASSERT_EQ(f.propagate_increment(V3(accel * S(0.01)), F::level(), S(0.01)), Status::ok);
        ASSERT_EQ(twin.propagate_increment(V3(accel * S(0.01)), F::level(), S(0.01)), Status::ok);
      } else {
        ASSERT_EQ(f.propagate(accel, F::level(), S(0.01)), Status::ok);
        ASSERT_EQ(twin.propagate(accel, F::level(), S(0.01)), Status::ok);
      }
    }
    expect_same_state(f, twin);
  }
}

TYPED_TEST(BadInput, GpsRejectsAndLeavesStateUntouched) {
  using S = TypeParam;
  using V3 = typename Fixture<S>::V3;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  for (const bool fixed_gain : {false, true}) {
    auto f = settled_filter<S>(fixed_gain);
    const auto twin = f;
    EXPECT_EQ(f.update_gps(V3(nan, S(0), S(-10))).status, Status::non_finite_input);
    EXPECT_EQ(f.update_gps(V3(S(0), inf, S(-10))).status, Status::non_finite_input);
    EXPECT_EQ(f.update_gps(V3(S(0), S(0), S(-10)), nan).status, Status::non_finite_input);
    EXPECT_EQ(f.counters().gps.invalid, 3u);
    EXPECT_EQ(f.counters().gps.accepted, twin.counters().gps.accepted);
    expect_same_state(f, twin);
  }
}

TYPED_TEST(BadInput, NotInitialisedAndBadConfig) {
  using S = TypeParam;
  using F = Fixture<S>;
  using V3 = typename F::V3;
  heliest::TranslationFilter<S> f;
  EXPECT_EQ(f.propagate(F::hover(), F::level(), S(0.01)), Status::not_initialised);
  EXPECT_EQ(f.update_gps(V3::Zero()).status, Status::not_initialised);
  EXPECT_EQ(f.counters().rejected_propagations, 1u);
  EXPECT_EQ(f.counters().gps.invalid, 1u);
  EXPECT_EQ(f.initialise(V3(std::numeric_limits<S>::quiet_NaN(), S(0), S(0))), Status::non_finite_input);
  heliest::Matrix6<S> P0 = heliest::Matrix6<S>::Identity();
  P0(4, 4) = S(-1);
  EXPECT_EQ(f.initialise(V3::Zero(), V3::Zero(), P0), Status::bad_covariance);
  EXPECT_FALSE(f.initialised());

  heliest::TranslationFilterConfig<S> bad;
  bad.sigma_q = S(0);
  heliest::TranslationFilter<S> g(bad);
  EXPECT_EQ(g.initialise(V3::Zero()), Status::bad_noise);
  bad = heliest::TranslationFilterConfig<S>();
  bad.max_dt = bad.min_dt / S(2);
  EXPECT_EQ(g.set_config(bad), Status::bad_noise);
  bad = heliest::TranslationFilterConfig<S>();
  bad.gravity = std::numeric_limits<S>::infinity();
  EXPECT_EQ(g.set_config(bad), Status::bad_noise);
  bad = heliest::TranslationFilterConfig<S>();
  bad.fixed_gain = true;
  bad.gps_period = S(-1);
  EXPECT_EQ(g.set_config(bad), Status::bad_noise);
  EXPECT_EQ(g.set_config(heliest::TranslationFilterConfig<S>()), Status::ok);
  EXPECT_EQ(g.initialise(V3::Zero()), Status::ok);
}

}  // namespace
}  // namespace heliest::test

// AttitudeFilter: statistical consistency over a Monte Carlo, the updates' algebra against closed
// forms, the gates, yaw wrap-around and bad input.

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "support/attitude_world.hpp"
#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/common/chi_square.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using heliest::Status;
using heliest::test::AttitudeWorld;

struct NeesStats {
  double anees = 0;       // time- and run-averaged NEES of the 6 error states
  double final_bias_err = 0;
  double final_bias_sigma = 0;
};

// The paper's set-up: 100 Hz gyro increments, 10 Hz inclinometers and compass with sigma 0.01 rad.
template <typename Scalar>
NeesStats monte_carlo(int runs, double duration, bool with_sigma_w_in_filter) {
  const double dt = 0.01;
  const double sigma_b0 = 0.5 * heliest::deg;
  double sum = 0, count = 0, bias_err = 0, bias_sigma = 0;
  for (int run = 0; run < runs; ++run) {
    heliest::test::Rng init(1000 + run);
    AttitudeWorld world(run + 1, init.normal3() * sigma_b0);
    heliest::AttitudeFilterConfig<Scalar> cfg;
    if (!with_sigma_w_in_filter) cfg.sigma_w = Scalar(0);  // the wrong-but-plausible filter
    cfg.initial_sigma_bias = Scalar(sigma_b0);
    cfg.initial_sigma_attitude = Scalar(0.02);
    cfg.gate_compass = cfg.gate_inclinometer = Scalar(0);  // no gate: count every sample
    heliest::AttitudeFilter<Scalar> filter(cfg);
    // Start from a truth perturbed by the initial covariance, so the NEES starts consistent too.
    const Eigen::Vector3d dth0 = init.normal3() * 0.02;
    const auto q0 = heliest::Quaternion<double>::from_rotation_vector(dth0) * world.attitude();
    EXPECT_EQ(filter.initialise(q0.cast<Scalar>()), Status::ok);
    const int steps = int(duration / dt + 0.5);
    for (int k = 1; k <= steps; ++k) {
      const Eigen::Vector3d inc = world.step(dt);
      EXPECT_EQ(filter.propagate_increment(inc.cast<Scalar>(), Scalar(dt)), Status::ok);
      if (k % 10 == 0) {
        const auto e = world.euler();
        filter.update_inclinometers(Scalar(world.noisy(e.phi)), Scalar(world.noisy(e.theta)));
        filter.update_compass(Scalar(heliest::wrap_pi(world.noisy(e.psi))));
        Eigen::Matrix<double, 6, 1> err;
        err.head<3>() = world.attitude().small_angle_from(filter.quaternion().template cast<double>());
        err.tail<3>() = world.bias - filter.bias().template cast<double>();
        const Eigen::Matrix<double, 6, 6> P = filter.covariance().template cast<double>();
        sum += err.dot(P.ldlt().solve(err));
        count += 1;
      }
    }
    bias_err += (world.bias - filter.bias().template cast<double>()).norm() / runs;
    bias_sigma += std::sqrt(double(filter.covariance().template bottomRightCorner<3, 3>().trace())) / runs;
  }
  return {sum / count, bias_err, bias_sigma};
}

template <typename Scalar>
class AttitudeFilterTest : public ::testing::Test {};
TYPED_TEST_SUITE(AttitudeFilterTest, heliest::test::Scalars, heliest::test::ScalarNames);

TYPED_TEST(AttitudeFilterTest, NeesInsideChiSquareBoundsAndBiasConverges) {
  const int runs = 50;
  const NeesStats s = monte_carlo<TypeParam>(runs, 300.0, true);
  // 95 % interval of the run-average of N chi-square(6) variables at one time; the time average over
  // correlated samples varies less, so this interval is conservative for it.
  const double lo = heliest::chi_square_quantile(0.025, 6 * runs) / runs;
  const double hi = heliest::chi_square_quantile(0.975, 6 * runs) / runs;
  EXPECT_GT(s.anees, lo);
  EXPECT_LT(s.anees, hi);
  this->RecordProperty("anees", std::to_string(s.anees));
  // Bias: from 0.5 deg/s of initial uncertainty to an error of the size the filter claims.
  EXPECT_LT(s.final_bias_err, 3 * s.final_bias_sigma);
  EXPECT_LT(s.final_bias_err, 0.02 * 0.5 * heliest::deg * std::sqrt(3.0));
  std::printf("ANEES %.3f in [%.3f, %.3f]; final |bias error| %.3g rad/s (filter sigma %.3g)\n", s.anees, lo, hi,
              s.final_bias_err, s.final_bias_sigma);
}

TEST(AttitudeFilterTest, FilterWithoutRateRandomWalkFailsTheSameCheck) {
  // Q_k without its sigma_w terms: the bias covariance collapses while the true bias keeps walking.
  const int runs = 50;
  const NeesStats s = monte_carlo<double>(runs, 300.0, false);
  const double hi = heliest::chi_square_quantile(0.975, 6 * runs) / runs;
  std::printf("wrong filter ANEES %.3f (bound %.3f)\n", s.anees, hi);
  EXPECT_GT(s.anees, 2 * hi);
}

TYPED_TEST(AttitudeFilterTest, AttitudeUpdateMatchesScalarKalmanAlgebra) {
  // With P = diag(s0^2 I, sb^2 I) and R = s^2 I, one update moves the attitude by the fraction
  // s0^2/(s0^2+s^2) of the residual and leaves variance s0^2 s^2/(s0^2+s^2): the scalar Kalman filter.
  using S = TypeParam;
  heliest::AttitudeFilter<S> f;
  const double s0 = 0.05, sb = 0.01, s = 0.02;
  heliest::Matrix6<S> P0 = heliest::Matrix6<S>::Zero();
  P0.diagonal() << S(s0 * s0), S(s0 * s0), S(s0 * s0), S(sb * sb), S(sb * sb), S(sb * sb);
  ASSERT_EQ(f.initialise(heliest::Quaternion<S>(), heliest::Vector3<S>::Zero(), P0), Status::ok);
  const Eigen::Vector3d residual(0.01, -0.02, 0.015);
  const auto r = f.update_attitude(heliest::Quaternion<double>::from_rotation_vector(residual).cast<S>(), S(s));
  ASSERT_EQ(r.status, Status::ok);
  const double g = s0 * s0 / (s0 * s0 + s * s);
  const double tol = heliest::test::is_float<S> ? 1e-6 : 1e-14;
  EXPECT_LT((f.quaternion().template cast<double>().small_angle_from(heliest::Quaternion<double>()) - g * residual).norm(), tol);
  EXPECT_NEAR(double(f.covariance()(0, 0)), s0 * s0 * s * s / (s0 * s0 + s * s), 1e-6 * s0 * s0);
  EXPECT_NEAR(double(f.covariance()(3, 3)), sb * sb, 1e-9);  // uncorrelated bias is untouched
  EXPECT_NEAR(double(r.nis), residual.squaredNorm() / (s0 * s0 + s * s), 1e-3);
}

TYPED_TEST(AttitudeFilterTest, YawInnovationWrapsAtPi) {
  using S = TypeParam;
  heliest::AttitudeFilter<S> f;
  const double yaw = 179.0 * heliest::deg;
  ASSERT_EQ(f.initialise(heliest::quaternion_from_euler(heliest::Euler<S>{S(0), S(0), S(yaw)})), Status::ok);
  const auto r = f.update_compass(S(-179.0 * heliest::deg));
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_NEAR(double(r.innovation(0)), 2.0 * heliest::deg, 1e-5);
  // The estimate moved toward +180 and beyond, across the wrap, not back through 0.
  EXPECT_GT(std::fabs(double(f.euler().psi)), yaw - 1e-6);
}

TYPED_TEST(AttitudeFilterTest, GateRejectsOutliersCountsThemAndLeavesTheState) {
  using S = TypeParam;
  heliest::AttitudeFilter<S> f;
  ASSERT_EQ(f.initialise(heliest::Quaternion<S>()), Status::ok);
  for (int i = 0; i < 200; ++i) {
    f.propagate(heliest::Vector3<S>::Zero(), S(0.01));
    if (i % 10 == 0) { f.update_compass(S(0)); f.update_inclinometers(S(0), S(0)); }
  }
  const auto q = f.quaternion().coeffs();
  const auto P = f.covariance();
  const auto r = f.update_compass(S(0.5));  // 50 sigma
  EXPECT_EQ(r.status, Status::rejected_by_gate);
  EXPECT_GT(double(r.nis), double(f.config().gate_compass));
  EXPECT_EQ(f.counters().compass.gated, 1u);
  EXPECT_EQ(f.quaternion().coeffs(), q);
  EXPECT_EQ(f.covariance(), P);
  const auto r2 = f.update_inclinometers(S(0.3), S(-0.3));
  EXPECT_EQ(r2.status, Status::rejected_by_gate);
  EXPECT_EQ(f.counters().inclinometer.gated, 1u);
}

TYPED_TEST(AttitudeFilterTest, CovarianceStaysSymmetricPositiveDefinite) {
  using S = TypeParam;
  heliest::AttitudeFilter<S> f;
  ASSERT_EQ(f.initialise(heliest::Quaternion<S>()), Status::ok);
  heliest::test::Rng rng(5);
  for (int i = 0; i < 20000; ++i) {
    f.propagate((rng.normal3() * 0.5).cast<S>(), S(0.01));
    if (i % 10 == 0) {
      const auto e = f.euler();
      f.update_inclinometers(e.phi + S(0.01 * rng.normal()), e.theta + S(0.01 * rng.normal()));
      f.update_compass(e.psi + S(0.01 * rng.normal()));
    }
  }
  const auto P = f.covariance();
  EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), S(0));
  EXPECT_GT(double(Eigen::SelfAdjointEigenSolver<heliest::Matrix6<S>>(P).eigenvalues().minCoeff()), 0.0);
  EXPECT_NEAR(double(f.quaternion().norm()), 1.0, 1e-6);
}

TYPED_TEST(AttitudeFilterTest, BadInputIsRejectedAndLeavesTheState) {
  using S = TypeParam;
  heliest::AttitudeFilter<S> f;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  // Before initialisation.
  EXPECT_EQ(f.propagate(heliest::Vector3<S>::Zero(), S(0.01)), Status::not_initialised);
  EXPECT_EQ(f.update_compass(S(0)).status, Status::not_initialised);
  // Non-unit and non-finite initial quaternions.
  EXPECT_EQ(f.initialise(heliest::Quaternion<S>(S(0), S(0), S(0), S(2))), Status::not_unit_quaternion);
  EXPECT_EQ(f.initialise(heliest::Quaternion<S>(nan, S(0), S(0), S(1))), Status::non_finite_input);
  EXPECT_FALSE(f.initialised());
  ASSERT_EQ(f.initialise(heliest::Quaternion<S>(), heliest::Vector3<S>(S(0.001), S(0), S(0))), Status::ok);
  f.propagate(heliest::Vector3<S>(S(0.1), S(0.2), S(0.3)), S(0.01));
  const auto q = f.quaternion().coeffs();
  const auto b = f.bias();
  const auto P = f.covariance();
  EXPECT_EQ(f.propagate(heliest::Vector3<S>(nan, S(0), S(0)), S(0.01)), Status::non_finite_input);
  EXPECT_EQ(f.propagate(heliest::Vector3<S>(inf, S(0), S(0)), S(0.01)), Status::non_finite_input);
  EXPECT_EQ(f.propagate(heliest::Vector3<S>::Zero(), S(0)), Status::bad_dt);
  EXPECT_EQ(f.propagate(heliest::Vector3<S>::Zero(), S(-0.01)), Status::bad_dt);
  EXPECT_EQ(f.propagate(heliest::Vector3<S>::Zero(), nan), Status::bad_dt);
  EXPECT_EQ(f.propagate(heliest::Vector3<S>::Zero(), S(1e6)), Status::bad_dt);
  EXPECT_EQ(f.propagate(heliest::Vector3<S>(S(1e3), S(0), S(0)), S(0.01)), Status::rate_out_of_range);
  EXPECT_EQ(f.propagate_increment(heliest::Vector3<S>(S(1e3), S(0), S(0)), S(0.01)), Status::rate_out_of_range);
  EXPECT_EQ(f.update_compass(nan).status, Status::non_finite_input);
  EXPECT_EQ(f.update_inclinometers(S(0), inf).status, Status::non_finite_input);
  EXPECT_EQ(f.update_attitude(heliest::Quaternion<S>(S(0), S(0), S(0), S(3))).status, Status::not_unit_quaternion);
  EXPECT_EQ(f.counters().rejected_propagations, 9u);  // 8 here and one before initialise()
  EXPECT_EQ(f.quaternion().coeffs(), q);
  EXPECT_EQ(f.bias(), b);
  EXPECT_EQ(f.covariance(), P);
  // Bad settings are refused.
  auto cfg = f.config();
  cfg.sigma_r = S(-1);
  EXPECT_EQ(f.set_config(cfg), Status::bad_noise);
}

}  // namespace
}  // namespace heliest::test

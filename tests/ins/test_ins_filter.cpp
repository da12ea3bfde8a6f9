// The coupled inertial filter (ins_filter.hpp): the measurement models' Jacobians against central
// differences of the models' equations written out here; the strapdown step (ins_nominal.hpp)
// against a Gauss-Legendre quadrature of an analytic flight on the rotating Earth, with its order
// measured; and bad input. The Monte Carlo NEES is in test_ins_nees.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <utility>

#include "heliest/common/chi_square.hpp"
#include "heliest/ins/ins_filter.hpp"
#include "heliest/ins/ins_measurements.hpp"
#include "support.hpp"
#include "ins_flight.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {


// x (+) dx with the filter's error convention (ins_types.hpp), written out here.
State perturbed(const State& x, const Vec15& dx) {
  State y = x;
  y.q = (Quatd::from_rotation_vector(dx.segment<3>(0)) * x.q).normalized();
  y.v += dx.segment<3>(3);
  y.p += dx.segment<3>(6);
  y.gyro_bias += dx.segment<3>(9);
  y.accel_bias += dx.segment<3>(12);
  return y;
}

State some_state() {
  State x;
  x.q = Quatd::from_rotation_vector(Vector3d(0.3, -0.5, 2.1));
  x.v = Vector3d(12.0, -3.0, 1.0);
  x.p = Vector3d(40.0, 25.0, -30.0);
  x.gyro_bias = Vector3d(0.01, -0.02, 0.005);
  x.accel_bias = Vector3d(0.05, 0.1, -0.08);
  return x;
}

// d h / d dx by central differences, h written from the measurement equations (not the code's H).
template <int M, typename H>
Eigen::Matrix<double, M, 15> numerical_jacobian(const State& x, const H& h) {
  Eigen::Matrix<double, M, 15> J;
  const double e = 1e-6;
  for (int j = 0; j < 15; ++j) {
    Vec15 d = Vec15::Zero();
    d(j) = e;
    J.col(j) = (h(perturbed(x, d)) - h(perturbed(x, -d))) / (2 * e);
  }
  return J;
}

TEST(InsModels, GpsPositionJacobianMatchesDifferences) {
  const State x = some_state();
  const Vector3d lever(0.8, -0.3, -1.2);
  const auto h = [&](const State& s) -> Vector3d { return s.p + s.q.body_to_nav() * lever; };
  const auto m = heliest::ins::gps_position_model(x, lever, Vector3d(1, 2, 3));
  EXPECT_LT((m.H - numerical_jacobian<3>(x, h)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((m.residual - (Vector3d(1, 2, 3) - h(x))).norm(), 1e-12);
}

TEST(InsModels, GpsVelocityJacobianMatchesDifferencesIncludingTheGyroBias) {
  const State x = some_state();
  const Vector3d lever(0.8, -0.3, -1.2), measured_rate(0.5, -0.4, 0.9);
  // The body rate is the measured rate less the bias: a bias error moves the antenna's velocity.
  const auto h = [&](const State& s) -> Vector3d {
    return s.v + s.q.body_to_nav() * (measured_rate - s.gyro_bias).cross(lever);
  };
  const auto m = heliest::ins::gps_velocity_model(x, lever, Vector3d(measured_rate - x.gyro_bias), Vector3d(Vector3d::Zero()));
  EXPECT_LT((m.H - numerical_jacobian<3>(x, h)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(InsModels, YawJacobianMatchesDifferencesUpToNearlyVertical) {
  for (const double pitch : {0.0, 0.7, 1.45, -1.5}) {
    State x = some_state();
    x.q = Quatd::from_rotation_matrix(body_to_ned(0.4, pitch, 2.5).transpose());
    const auto h = [](const State& s) -> Eigen::Matrix<double, 1, 1> {
      const Matrix3d R = s.q.body_to_nav();
      return Eigen::Matrix<double, 1, 1>(std::atan2(R(1, 0), R(0, 0)));
    };
    const auto m = heliest::ins::yaw_model(x, 2.5);
    EXPECT_NEAR(m.residual(0), 0.0, 1e-9) << pitch;
    EXPECT_LT((m.H - numerical_jacobian<1>(x, h)).cwiseAbs().maxCoeff(), 1e-6 / std::cos(pitch)) << pitch;
  }
}

struct StrapdownErrors {
  double attitude, velocity, position;
};

StrapdownErrors strapdown_errors(double dt, double duration) {
  const Flight flight;
  heliest::InsFilterConfig<double> cfg;
  cfg.nav = flight.nav;
  heliest::InsFilter<double> filter(cfg);
  EXPECT_EQ(filter.initialise(flight.truth(0.0)), heliest::Status::ok);
  const int steps = int(std::lround(duration / dt));
  for (int k = 1; k <= steps; ++k)
    EXPECT_EQ(filter.propagate(flight.dtheta((k - 1) * dt, k * dt), flight.dv((k - 1) * dt, k * dt), dt),
              heliest::Status::ok);
  const State truth = flight.truth(steps * dt), &x = filter.state();
  return {truth.q.angle_to(x.q), (truth.v - x.v).norm(), (truth.p - x.p).norm()};
}

TEST(InsStrapdown, FollowsTheAnalyticFlightToSecondOrder) {
  const StrapdownErrors coarse = strapdown_errors(0.02, 20.0), fine = strapdown_errors(0.01, 20.0);
  // At 100 Hz, 20 s of turning, oscillating flight on the rotating Earth without any aiding: the
  // attitude within 2 urad, and the velocity and position within what that tilt does to gravity
  // over the flight (g e T and g e T^2 / 2).
  const double e = 2e-6, T = 20.0, g = 9.8;
  EXPECT_LT(fine.attitude, e);
  EXPECT_LT(fine.velocity, g * e * T);
  EXPECT_LT(fine.position, g * e * T * T / 2);
  // Halving the step divides each error by about 4.
  EXPECT_GT(coarse.attitude / fine.attitude, 3.0) << coarse.attitude << " " << fine.attitude;
  EXPECT_GT(coarse.velocity / fine.velocity, 3.0) << coarse.velocity << " " << fine.velocity;
  EXPECT_GT(coarse.position / fine.position, 3.0) << coarse.position << " " << fine.position;
}

// Sculling: the body rolls back and forth (10 Hz, 0.02 rad) while it swings sideways in phase with the
// rate, so the rate and the specific force across it are in phase and rectify into a steady
// vertical specific force that exists only over the rotation (Savage, Strapdown Analytics, ch. 7).
// The rotation term of eq. I5 must carry it: without it the velocity drifts. (The two-sample
// sculling term matters less here, 10 samples a cycle; its own check is the next test.)
struct Sculling {
  heliest::ins::NavFrame<double> nav;
  double W = 2 * heliest::pi * 10.0, roll = 0.02, A = 5.0;
  Sculling() { nav.earth_rotation = false; }
  Vector3d position(double t) const { return {0.0, -A / (W * W) * std::cos(W * t), 0.0}; }
  Vector3d velocity(double t) const { return {0.0, A / W * std::sin(W * t), 0.0}; }
  Matrix3d attitude(double t) const { return body_to_ned(roll * std::sin(W * t), 0.0, 0.0); }
  Vector3d gyro(double t) const { return {roll * W * std::cos(W * t), 0.0, 0.0}; }
  Vector3d accel(double t) const {
    return attitude(t).transpose() * (Vector3d(0.0, A * std::cos(W * t), 0.0) - nav.gravity(position(t)));
  }
};

TEST(InsStrapdown, ScullingMotionLeavesNoVelocityDrift) {
  const Sculling m;
  heliest::InsFilterConfig<double> cfg;
  cfg.nav = m.nav;
  heliest::InsFilter<double> filter(cfg);
  State x0;
  x0.q = Quatd::from_rotation_matrix(m.attitude(0.0).transpose());
  x0.v = m.velocity(0.0);
  x0.p = m.position(0.0);
  ASSERT_EQ(filter.initialise(x0), heliest::Status::ok);
  const double dt = 0.01, T = 10.0;
  for (int k = 1; k <= int(T / dt); ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    const Vector3d dth = gauss_legendre(t0, t1, 8, [&m](double t) { return m.gyro(t); });
    const Vector3d dv = gauss_legendre(t0, t1, 8, [&m](double t) { return m.accel(t); });
    ASSERT_EQ(filter.propagate(dth, dv, dt), heliest::Status::ok);
  }
  // A step that took the specific force in the body axes of its start (dv_n = R0 dv) would miss the
  // part of it that the roll within the step turns across the vertical: in phase with the rate,
  // (roll W)(A) dt / 4 on average, 0.16 m/s over the 10 s. The rotation and sculling terms must
  // remove most of it: the bound leaves a fifth.
  const double uncorrected = m.roll * m.W * m.A * dt / 4 * T;
  EXPECT_LT((filter.state().v - m.velocity(T)).norm(), 0.2 * uncorrected) << "uncorrected " << uncorrected;
}

// The sculling term is exact for rates and forces linear across two steps (eq. I5): the increment in
// the start's body axes against int_0^dt C(0)^T C(t) f(t) dt with the body's turn integrated by RK4
// in 10 000 steps. A rate that changes fast (100 rad/s^2) across a steady 1 g: without the term the
// error is dt^3 |w1 x f0| / 12; with it, what is left is the second-order rotation, |w|^2 |f| dt^3 / 6.
TEST(InsStrapdown, TheScullingTermIsExactForLinearRatesAndForces) {
  const double T = 0.01;
  const Vector3d w0(0.01, -0.02, 0.005), w1(100.0, 20.0, -30.0), f0(0.5, -0.3, -9.8), f1(20.0, -5.0, 3.0);
  const auto w = [&](double t) -> Vector3d { return w0 + w1 * t; };
  const auto f = [&](double t) -> Vector3d { return f0 + f1 * t; };
  const auto increments = [&](double a, double b) {
    return std::make_pair(gauss_legendre(a, b, 4, w), gauss_legendre(a, b, 4, f));
  };
  // The oracle: R(t) = C(0)^T C(t) by RK4 of dR/dt = R [w x], the integral of R f by the trapezoid
  // on the same fine grid (Richardson-free: 1e4 steps put it far below the bounds).
  const int n = 10000;
  const double h = T / n;
  Matrix3d R = Matrix3d::Identity();
  Vector3d oracle = Vector3d::Zero();
  const auto rhs = [&](const Matrix3d& M, double t) -> Matrix3d { return M * cross_matrix(w(t)); };
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Vector3d before = R * f(t);
    const Matrix3d k1 = rhs(R, t), k2 = rhs(R + k1 * (h / 2), t + h / 2), k3 = rhs(R + k2 * (h / 2), t + h / 2),
                   k4 = rhs(R + k3 * h, t + h);
    R += (k1 + 2 * k2 + 2 * k3 + k4) * (h / 6);
    oracle += (before + R * f(t + h)) * (h / 2);
  }
  heliest::ins::StrapdownStep<double> s;
  std::tie(s.dtheta, s.dv) = increments(0.0, T);
  std::tie(s.dtheta_prev, s.dv_prev) = increments(-T, 0.0);
  s.dt = T;
  const double wmax = (w0 + w1 * T).norm(), second_order = wmax * wmax * f0.norm() * T * T * T / 6;
  const double without = T * T * T * w1.cross(f0).norm() / 12;
  EXPECT_LT((heliest::ins::body_velocity_increment(s) - oracle).norm(), second_order + 1e-9);
  // The rotation term alone: the first-order error is there (and above the bound by far).
  const Vector3d rotation_only = s.dv + s.dtheta.cross(s.dv) / 2;
  EXPECT_GT((rotation_only - oracle).norm(), 0.5 * without);
  EXPECT_GT(without, 10 * second_order);
}

// ---- bad input --------------------------------------------------------------------------------

template <typename Scalar>
class InsBadInput : public ::testing::Test {};
TYPED_TEST_SUITE(InsBadInput, Scalars, ScalarNames);

TYPED_TEST(InsBadInput, RefusedInputsLeaveTheStateExactlyAsItWas) {
  using S = TypeParam;
  using V = heliest::Vector3<S>;
  heliest::InsFilter<S> filter;
  EXPECT_EQ(filter.propagate(V::Zero(), V(0, 0, S(-0.098)), S(0.01)), heliest::Status::not_initialised);
  heliest::ins::NominalState<S> x0;
  ASSERT_EQ(filter.initialise(x0), heliest::Status::ok);
  ASSERT_EQ(filter.propagate(V::Zero(), V(0, 0, S(-0.0979)), S(0.01)), heliest::Status::ok);
  const auto before = filter.state();
  const auto P = filter.covariance();
  const S nan = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(filter.propagate(V(nan, 0, 0), V::Zero(), S(0.01)), heliest::Status::non_finite_input);
  EXPECT_EQ(filter.propagate(V::Zero(), V::Zero(), S(-0.01)), heliest::Status::bad_dt);
  EXPECT_EQ(filter.propagate(V::Zero(), V::Zero(), S(1.0)), heliest::Status::bad_dt);
  EXPECT_EQ(filter.propagate(V(S(0.5), 0, 0), V::Zero(), S(0.01)), heliest::Status::rate_out_of_range);
  EXPECT_EQ(filter.propagate(V::Zero(), V(S(5), 0, 0), S(0.01)), heliest::Status::specific_force_out_of_range);
  EXPECT_EQ(filter.update_gps_position(V(nan, 0, 0)).status, heliest::Status::non_finite_input);
  EXPECT_EQ(filter.update_gps_position(V(S(1000), 0, 0)).status, heliest::Status::rejected_by_gate);
  EXPECT_EQ(filter.update_gps_velocity(V(0, S(100), 0)).status, heliest::Status::rejected_by_gate);
  EXPECT_EQ(filter.update_field_heading(V::Zero(), V(1, 0, 0)).status, heliest::Status::degenerate_vector);
  EXPECT_EQ(filter.update_gravity(V::Zero(), V::Zero()).status, heliest::Status::degenerate_vector);
  EXPECT_EQ(filter.state().q.coeffs(), before.q.coeffs());
  EXPECT_EQ(filter.state().v, before.v);
  EXPECT_EQ(filter.state().p, before.p);
  EXPECT_EQ(filter.covariance(), P);
  EXPECT_EQ(filter.counters().rejected_propagations, 6u);
  EXPECT_EQ(filter.counters().gps_position.gated, 1u);
  EXPECT_EQ(filter.counters().gps_position.invalid, 1u);

  heliest::InsFilterConfig<S> bad;
  bad.sigma_q = S(-1);
  heliest::InsFilter<S> refused(bad);
  EXPECT_EQ(refused.config_status(), heliest::Status::bad_noise);
  EXPECT_EQ(refused.initialise(x0), heliest::Status::bad_noise);
  heliest::ins::NominalState<S> tilted;
  tilted.q.coeffs() *= S(1.1);
  EXPECT_EQ(filter.initialise(tilted), heliest::Status::not_unit_quaternion);
}

}  // namespace
}  // namespace heliest::test

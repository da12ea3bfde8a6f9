// Typed property suite, attitude filter (float and double), at attitudes and rates from the one
// edge-case set (support/edge_cases.hpp):
//  - every update (inclinometers, compass, whole attitude) corrects the state exactly as the Kalman
//    update built from a numerical Jacobian of the measurement does. The measurement is formed from
//    Eigen's AngleAxis (R_true = R_hat exp([delta x]), a small rotation in body axes) and Z-Y-X Euler
//    angles read off the matrix, so nothing of heliest's Euler, Jacobian or gain code is reused;
//  - the covariance stays symmetric positive definite over long runs at the edge rates.
// (Phi and Q_k against the matrix exponential at the same edge set: test_transition.cpp.)

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Geometry>

#include "heliest/attitude/attitude_filter.hpp"
#include "support.hpp"
#include "support/linalg.hpp"
#include "support/edge_cases.hpp"

namespace heliest::test {
namespace {

using Mat6d = Eigen::Matrix<double, 6, 6>;
using Vec6d = Eigen::Matrix<double, 6, 1>;

/// Z-Y-X Euler angles (phi, theta, psi) of a body-to-NED matrix R = Rz(psi) Ry(theta) Rx(phi).
Eigen::Vector3d euler_of(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}
Eigen::Matrix3d small_rotation(const Eigen::Vector3d& d) {
  const double a = d.norm();
  if (a == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, d / a).toRotationMatrix();
}
double wrap(double a) { return std::remainder(a, two_pi); }

/// Central-difference Jacobian of the Euler angles of R_hat exp([delta x]) at delta = 0, rows `rows`.
Eigen::MatrixXd numerical_jacobian(const Eigen::Matrix3d& R_hat, int first_row, int rows) {
  const double h = 1e-6;
  Eigen::MatrixXd J(rows, 3);
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * h;
    const Eigen::Vector3d ep = euler_of(R_hat * small_rotation(d)), em = euler_of(R_hat * small_rotation(-d));
    for (int i = 0; i < rows; ++i) J(i, j) = wrap(ep(first_row + i) - em(first_row + i)) / (2 * h);
  }
  return J;
}

/// A random SPD prior coupling attitude and bias errors, attitude sigma about 0.05 rad.
Mat6d random_prior(Rng& rng) {
  Mat6d A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = rng.normal();
  Mat6d P = A * A.transpose() * 2e-4 + Mat6d::Identity() * 1e-4;
  return (P + P.transpose()) / 2;
}

template <typename Scalar>
class AttitudeProperties : public ::testing::Test {};
TYPED_TEST_SUITE(AttitudeProperties, Scalars, ScalarNames);

enum class Kind { inclinometers, compass, attitude };

template <typename S>
void check_update(Kind kind, const Eigen::Vector3d& rotation_vector, Rng& rng, const std::string& where) {
  using Q = Quaternion<S>;
  const double tol = is_float<S> ? 3e-3 : 1e-6;
  const Q q0 = Q::from_rotation_vector(rotation_vector.cast<S>());
  // The oracle's R_hat: the active rotation of exactly the quaternion the filter holds, by Eigen
  // (a JPL q's components are those of the Hamilton quaternion of the body-to-NED rotation).
  const Eigen::Matrix3d R_hat =
      Eigen::Quaterniond(double(q0[3]), double(q0[0]), double(q0[1]), double(q0[2])).normalized().toRotationMatrix();
  const Eigen::Vector3d e = euler_of(R_hat);
  if (std::fabs(e(1)) > 1.2) return;  // near gimbal lock the Euler measurements are ill-posed
  AttitudeFilterConfig<S> cfg;
  cfg.gate_inclinometer = cfg.gate_compass = cfg.gate_attitude = S(0);
  AttitudeFilter<S> f(cfg);
  const Mat6d P0 = random_prior(rng);
  ASSERT_EQ(f.initialise(q0, Vector3<S>::Zero(), P0.cast<S>()), Status::ok);
  const Mat6d P = f.covariance().template cast<double>();
  const double sigma = 0.02;
  Eigen::MatrixXd H, z;
  int m = 0;
  switch (kind) {
    case Kind::inclinometers: {
      m = 2;
      H = numerical_jacobian(R_hat, 0, 2);
      z = Eigen::Vector2d(rng.normal() * 0.01, rng.normal() * 0.01);
      ASSERT_EQ(f.update_inclinometers(S(e(0) + z(0)), S(e(1) + z(1)), S(sigma)).status, Status::ok) << where;
      break;
    }
    case Kind::compass: {
      m = 1;
      H = numerical_jacobian(R_hat, 2, 1);
      // (a dynamic vector, not a fixed 1x1 one assigned to z: GCC 12 at -O2 misreads Eigen's packet
      // copy of that temporary as an out-of-bounds read, -Warray-bounds)
      z = Eigen::VectorXd::Constant(1, rng.normal() * 0.01);
      ASSERT_EQ(f.update_compass(S(wrap(e(2) + z(0))), S(sigma)).status, Status::ok) << where;
      break;
    }
    case Kind::attitude: {
      m = 3;
      H = Eigen::Matrix3d::Identity();  // the measurement is the rotation itself: R_meas = R_hat exp([z x])
      const Eigen::Vector3d d = rng.normal3(0.01);
      z = d;
      const Eigen::Matrix3d R_meas = R_hat * small_rotation(d);
      // The JPL quaternion with C(q) = R_meas^T has the components of Eigen's (Hamilton) quaternion
      // of the active rotation R_meas.
      const Eigen::Quaterniond eq(R_meas);
      const Q qm(S(eq.x()), S(eq.y()), S(eq.z()), S(eq.w()));
      ASSERT_EQ(f.update_attitude(qm.normalized(), S(sigma)).status, Status::ok) << where;
      break;
    }
  }
  Eigen::MatrixXd Hfull = Eigen::MatrixXd::Zero(m, 6);
  Hfull.leftCols(3) = H;
  const Eigen::MatrixXd Sd = Hfull * P * Hfull.transpose() + Eigen::MatrixXd::Identity(m, m) * sigma * sigma;
  const Vec6d dx = P * Hfull.transpose() * solve_ld(Sd, z).cast<double>();
  const Eigen::Vector3d dtheta = f.quaternion().small_angle_from(q0).template cast<double>();
  const Eigen::Vector3d db = f.bias().template cast<double>();
  const double scale = dx.cwiseAbs().maxCoeff();
  EXPECT_LT((dtheta - dx.head<3>()).cwiseAbs().maxCoeff(), tol * scale) << where << " attitude correction";
  EXPECT_LT((db - dx.tail<3>()).cwiseAbs().maxCoeff(), tol * scale) << where << " bias correction";
}

TYPED_TEST(AttitudeProperties, UpdatesMatchTheKalmanUpdateOfANumericalJacobian) {
  Rng rng(41);
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                             Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, -2, 3).normalized(),
                                             Eigen::Vector3d(-0.3, 0.2, 0.9).normalized()};
  for (const EdgeCase& c : angle_edge_cases<TypeParam>())
    for (const auto& axis : axes)
      for (Kind k : {Kind::inclinometers, Kind::compass, Kind::attitude})
        check_update<TypeParam>(k, axis * c.value, rng, c.name + " about (" + std::to_string(axis.x()) + ", " +
                                                            std::to_string(axis.y()) + ", " +
                                                            std::to_string(axis.z()) + ") kind " +
                                                            std::to_string(int(k)));
}

TYPED_TEST(AttitudeProperties, CovarianceStaysSymmetricPositiveDefiniteAtEdgeRates) {
  using S = TypeParam;
  const double dt = 0.01;
  AttitudeFilterConfig<S> cfg;
  cfg.max_rate_norm = S(400);  // every edge theta = |w| dt up to pi at 100 Hz
  Rng rng(42);
  for (const EdgeCase& c : angle_edge_cases<S>()) {
    AttitudeFilter<S> f(cfg);
    ASSERT_EQ(f.initialise(Quaternion<S>()), Status::ok);
    const Eigen::Vector3d axis = rng.unit3();
    for (int k = 1; k <= 1000; ++k) {
      const Eigen::Vector3d w = axis * (c.value / dt) * (1 + 1e-3 * std::sin(0.1 * k));
      const Status s = (k & 1) ? f.propagate(w.cast<S>(), S(dt)) : f.propagate_increment((w * dt).cast<S>(), S(dt));
      ASSERT_EQ(s, Status::ok) << c.name << " step " << k;
      const Euler<S> e = f.euler();
      if (k % 10 == 0 && std::fabs(double(e.theta)) < 1.2) f.update_inclinometers(e.phi, e.theta);
      if (k % 10 == 5 && std::fabs(double(e.theta)) < 1.2) f.update_compass(e.psi);
      if (k % 50 == 25) f.update_attitude(f.quaternion());
      const auto& P = f.covariance();
      ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), S(0)) << c.name << " step " << k;
      if (k % 100 == 0) {
        ASSERT_TRUE(positive_definite(P)) << c.name << " step " << k;
      }
    }
  }
}

}  // namespace
}  // namespace heliest::test

// The coupled filter's Phi (eqs. I8-I12) and Q_d (eq. I14) against an independent oracle: the
// time-varying error dynamics over the step (the body, and with it R, turning at the step's rate)
// integrated as a product of 2000 matrix exponentials, each of the dynamics frozen at its sub-step's
// midpoint, and the noise by Van Loan's method on each sub-step (Eigen's MatrixFunctions, scaling and
// squaring). At the IMU period (10 ms) and at ten times it; every block is held to the truncation
// the header states. The covariance propagation by blocks (eq. I13, ins_covariance.hpp) against the
// dense Phi P Phi^T + Q; the Joseph form by its rank-M factors (eq. I17) against the dense one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <unsupported/Eigen/MatrixFunctions>

#include "heliest/ins/ins_covariance.hpp"
#include "heliest/ins/ins_process_noise.hpp"
#include "heliest/ins/ins_transition.hpp"
#include "heliest/ins/normal_gravity.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

Matrix3d cross(const Vector3d& a) {
  Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

struct Case {
  Matrix3d R0;
  Vector3d w, f, W, G;
  double dt;
  double sigma_r = 2e-3, sigma_w = 3e-4, sigma_q = 0.08, sigma_ab = 2e-3;
};

Case make_case(double dt) {
  Case c;
  c.R0 = (Eigen::AngleAxisd(0.7, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.3, Vector3d::UnitY()) *
          Eigen::AngleAxisd(0.4, Vector3d::UnitX())).toRotationMatrix();
  c.w = Vector3d(0.4, -0.7, 1.1);      // 78 deg/s: a helicopter's quick manoeuvre
  c.f = Vector3d(1.5, -2.0, -11.0);    // 1.1 g with a sideways and forward part
  heliest::ins::NavFrame<double> nav;
  nav.latitude = 34.0 * heliest::deg;
  nav.height = 100.0;
  c.W = nav.earth_rate();
  c.G = nav.gravity_gradient(Vector3d(100.0, -50.0, -20.0));
  c.dt = dt;
  return c;
}

struct Oracle {
  MatrixXd Phi, Q;
};

// The error dynamics at time tau into the step (ins_transition.hpp's list, with R(tau) = R0 exp([w x] tau)).
Oracle oracle(const Case& c, int substeps) {
  const double h = c.dt / substeps;
  MatrixXd Phi = MatrixXd::Identity(15, 15), Q = MatrixXd::Zero(15, 15);
  const double wn = c.w.norm();
  const Vector3d axis = c.w / wn;
  for (int i = 0; i < substeps; ++i) {
    const double tau = (i + 0.5) * h;
    const Matrix3d R = c.R0 * Eigen::AngleAxisd(wn * tau, axis).toRotationMatrix();
    MatrixXd F = MatrixXd::Zero(15, 15);
    F.block<3, 3>(0, 0) = -cross(c.w);
    F.block<3, 3>(0, 9) = -Matrix3d::Identity();
    F.block<3, 3>(3, 0) = -R * cross(c.f);
    F.block<3, 3>(3, 3) = -2.0 * cross(c.W);
    F.block<3, 3>(3, 6) = c.G.asDiagonal();
    F.block<3, 3>(3, 12) = -R;
    F.block<3, 3>(6, 3) = Matrix3d::Identity();
    MatrixXd Gn = MatrixXd::Zero(15, 12);  // noises n_g, n_a, n_wg, n_wa
    Gn.block<3, 3>(0, 0) = -Matrix3d::Identity();
    Gn.block<3, 3>(3, 3) = -R;
    Gn.block<3, 3>(9, 6) = Matrix3d::Identity();
    Gn.block<3, 3>(12, 9) = Matrix3d::Identity();
    Eigen::VectorXd qc(12);
    qc << Vector3d::Constant(c.sigma_r * c.sigma_r), Vector3d::Constant(c.sigma_q * c.sigma_q),
        Vector3d::Constant(c.sigma_w * c.sigma_w), Vector3d::Constant(c.sigma_ab * c.sigma_ab);
    // Van Loan: exp([[-F, G Qc G^T], [0, F^T]] h) = [[., Phi^-1 Q], [0, Phi^T]].
    MatrixXd A = MatrixXd::Zero(30, 30);
    A.topLeftCorner(15, 15) = -F * h;
    A.topRightCorner(15, 15) = Gn * qc.asDiagonal() * Gn.transpose() * h;
    A.bottomRightCorner(15, 15) = F.transpose() * h;
    const MatrixXd E = A.exp();
    const MatrixXd Phi_i = E.bottomRightCorner(15, 15).transpose();
    const MatrixXd Q_i = Phi_i * E.topRightCorner(15, 15);
    Phi = Phi_i * Phi;
    Q = Phi_i * Q * Phi_i.transpose() + Q_i;
  }
  return {Phi, 0.5 * (Q + Q.transpose())};
}

template <typename Scalar>
heliest::ins::StepLinearisation<Scalar> linearisation(const Case& c) {
  heliest::ins::StepLinearisation<Scalar> s;
  s.R0 = c.R0.cast<Scalar>();
  s.w = c.w.cast<Scalar>();
  s.f = c.f.cast<Scalar>();
  s.earth_rate = c.W.cast<Scalar>();
  s.gradient = c.G.cast<Scalar>();
  s.dt = Scalar(c.dt);
  return s;
}

const char* kBlock[5] = {"theta", "v", "p", "b_g", "b_a"};

// Phi's truncation per block (ins_transition.hpp): Theta, Psi and the exact blocks to rounding;
// the others to the stated orders, with a factor of 3 for the constants the orders leave out.
double phi_bound(int r, int c, const Case& k) {
  const double dt = k.dt, w = k.w.norm(), f = k.f.norm(), W = k.W.norm(), G = k.G.cwiseAbs().maxCoeff();
  const double coriolis = W * dt;  // the first-order blocks' neglected relative terms
  if (r == 0 || r >= 3) return 0.0;
  if (r == 1) {  // velocity row
    if (c == 0) return 3 * (W * f * dt * dt + G * f * dt * dt * dt);
    if (c == 1) return 3 * coriolis * coriolis;
    if (c == 2) return 3 * G * coriolis * dt;
    if (c == 3) return 3 * (w * w * f * std::pow(dt, 4) + W * f * dt * dt * dt);
    if (c == 4) return 3 * (W * dt * dt + G * dt * dt * dt);
  }
  if (c == 0) return 3 * (W * f * std::pow(dt, 3) + G * f * std::pow(dt, 4));
  if (c == 1) return 3 * (coriolis * coriolis * dt + G * dt * dt * dt);
  if (c == 2) return 3 * G * G * std::pow(dt, 4) + 3 * G * coriolis * dt * dt;
  if (c == 3) return 3 * (w * w * f * std::pow(dt, 5) + W * f * std::pow(dt, 4));
  return 3 * (W * std::pow(dt, 3) + G * std::pow(dt, 4));
}

template <typename Scalar>
class InsTransition : public ::testing::Test {};
TYPED_TEST_SUITE(InsTransition, Scalars, ScalarNames);

TYPED_TEST(InsTransition, EveryBlockOfPhiMatchesTheMatrixExponentialToItsStatedOrder) {
  using Scalar = TypeParam;
  for (const double dt : {0.01, 0.1}) {
    const Case c = make_case(dt);
    const Oracle o = oracle(c, 2000);
    const MatrixXd Phi = heliest::ins::ins_transition(linearisation<Scalar>(c)).dense().template cast<double>();
    for (int r = 0; r < 5; ++r)
      for (int k = 0; k < 5; ++k) {
        const MatrixXd e = Phi.block<3, 3>(3 * r, 3 * k) - o.Phi.block<3, 3>(3 * r, 3 * k);
        const double scale = o.Phi.block<3, 3>(3 * r, 3 * k).cwiseAbs().maxCoeff();
        const double bound = phi_bound(r, k, c) + 1e3 * Tol<Scalar>::rel * std::max(scale, dt) + 1e-12;
        EXPECT_LE(e.cwiseAbs().maxCoeff(), bound)
            << "dt " << dt << " block " << kBlock[r] << "," << kBlock[k] << " scale " << scale;
      }
  }
}

TYPED_TEST(InsTransition, EveryBlockOfTheProcessNoiseMatchesVanLoanToItsStatedOrder) {
  using Scalar = TypeParam;
  for (const double dt : {0.01, 0.1}) {
    const Case c = make_case(dt);
    const Oracle o = oracle(c, 2000);
    heliest::ins::ImuNoise<Scalar> n;
    n.sigma_r = Scalar(c.sigma_r);
    n.sigma_w = Scalar(c.sigma_w);
    n.sigma_q = Scalar(c.sigma_q);
    n.sigma_ab = Scalar(c.sigma_ab);
    const MatrixXd Q = heliest::ins::ins_process_noise(linearisation<Scalar>(c), n).template cast<double>();
    // Below the attitude block R is held at R0 and Coriolis and G are left out: a relative O(|w| dt).
    const double rel = 3 * (c.w.norm() * dt + c.W.norm() * dt + c.G.cwiseAbs().maxCoeff() * dt * dt);
    for (int r = 0; r < 5; ++r)
      for (int k = 0; k < 5; ++k) {
        const MatrixXd e = Q.block<3, 3>(3 * r, 3 * k) - o.Q.block<3, 3>(3 * r, 3 * k);
        // The scale of a block: its own largest entry, or for a cross block the geometric mean of the
        // two diagonal blocks' (a zero cross block must come out zero to that precision).
        const double own = o.Q.block<3, 3>(3 * r, 3 * k).cwiseAbs().maxCoeff();
        const double diag = std::sqrt(o.Q.block<3, 3>(3 * r, 3 * r).cwiseAbs().maxCoeff() *
                                      o.Q.block<3, 3>(3 * k, 3 * k).cwiseAbs().maxCoeff());
        const bool exact = (r == 0 || r == 3) && (k == 0 || k == 3);  // the paper's eq. 19
        const double bound = (exact ? 0.0 : rel * std::max(own, 1e-3 * diag)) + 1e3 * Tol<Scalar>::rel * diag;
        EXPECT_LE(e.cwiseAbs().maxCoeff(), bound)
            << "dt " << dt << " block " << kBlock[r] << "," << kBlock[k] << " own " << own;
      }
  }
}

// max |A_ij - Ref_ij| / sqrt(Ref_ii Ref_jj): each entry against the scale a covariance gives it, so
// that a wrong small block is not hidden behind a large one.
double scaled_error(const MatrixXd& A, const MatrixXd& Ref) {
  double e = 0;
  for (int i = 0; i < Ref.rows(); ++i)
    for (int j = 0; j < Ref.cols(); ++j)
      e = std::max(e, std::fabs(A(i, j) - Ref(i, j)) / std::sqrt(Ref(i, i) * Ref(j, j)));
  return e;
}

// A step of random rate, specific force, attitude and period, with a gravity gradient and an Earth
// rate far above the real ones (every block of Phi weighs in) and noise densities that make Q_d's
// blocks the size of P's.
Case random_case(heliest::test::Rng& rng) {
  Case c;
  c.R0 = Eigen::AngleAxisd(3.0 * rng.uniform(), rng.unit3()).toRotationMatrix();
  c.w = rng.normal3(1.5);
  c.f = rng.normal3(4.0) + Vector3d(0, 0, -9.81);
  c.W = rng.normal3(0.05);
  c.G = rng.normal3(0.5);
  const double periods[3] = {0.0025, 0.01, 0.1};
  c.dt = periods[static_cast<int>(3.0 * rng.uniform()) % 3];
  c.sigma_r = c.sigma_w = c.sigma_q = c.sigma_ab = 1.0 / std::sqrt(c.dt);  // sigma^2 dt = 1
  return c;
}

// Eq. I13 by blocks against the dense Phi P Phi^T + Q_d, both from the same Phi and Q_d blocks, the
// dense one in double: the two orders of the same sums agree to rounding, entry by entry against the
// covariance's own scale (bounds 1e-14 in double, 3e-6 in float: 6.1e-16 and 3.2e-7 here), over 40
// steps, each from a random P and from P = 0 (which leaves Q_d alone: every block of it placed).
// And P' is exactly symmetric, bit for bit.
TYPED_TEST(InsTransition, SparsePropagationEqualsTheDenseProduct) {
  using Scalar = TypeParam;
  using Mat15 = heliest::ins::Matrix15<Scalar>;
  const double tol = heliest::test::is_float<Scalar> ? 3e-6 : 1e-14;
  heliest::test::Rng rng(7);
  double worst = 0, worst_q = 0;
  for (int k = 0; k < 40; ++k) {
    const Case c = random_case(rng);
    const auto lin = linearisation<Scalar>(c);
    const auto T = heliest::ins::ins_transition(lin);
    heliest::ins::ImuNoise<Scalar> n;
    n.sigma_r = Scalar(c.sigma_r);
    n.sigma_w = Scalar(c.sigma_w);
    n.sigma_q = Scalar(c.sigma_q);
    n.sigma_ab = Scalar(c.sigma_ab);
    const auto Q = heliest::ins::ins_process_noise_blocks(lin, n);
    Eigen::Matrix<double, 15, 15> L;
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j) L(i, j) = rng.normal();
    const Mat15 P = (L * L.transpose() + Eigen::Matrix<double, 15, 15>::Identity()).cast<Scalar>();
    const MatrixXd Phi = T.dense().template cast<double>(), Qd = Q.dense().template cast<double>();
    const MatrixXd dense = Phi * P.template cast<double>() * Phi.transpose() + Qd;
    const Mat15 sparse = heliest::ins::propagate_covariance(T, P, Q);
    const Mat15 noise_only = heliest::ins::propagate_covariance(T, Mat15(Mat15::Zero()), Q);
    const double e = scaled_error(sparse.template cast<double>(), dense);
    const double eq = scaled_error(noise_only.template cast<double>(), Qd);
    EXPECT_LT(e, tol) << "step " << k << " dt " << c.dt;
    EXPECT_LT(eq, tol) << "step " << k << " dt " << c.dt << ": Q_d alone";
    EXPECT_EQ(sparse, sparse.transpose()) << "step " << k;
    EXPECT_EQ(noise_only, noise_only.transpose()) << "step " << k;
    worst = std::max(worst, e);
    worst_q = std::max(worst_q, eq);
  }
  std::printf("worst scaled error %.3g, Q_d alone %.3g (bound %.3g)\n", worst, worst_q, tol);
}

// Eq. I17 by its rank-M factors (joseph_update) against the dense Joseph form (I - K H) P (I - K H)^T +
// K R K^T in double from the same inputs, for M = 1, 3 and 6 (the yaw, a GPS position or velocity and
// a whole fix), each with the optimal gain and with a wrong one (the optimal plus a random error: the
// Joseph form holds for any gain, and keeps P positive definite for any gain). Entry by entry against
// the prior's scale, bounds 1e-13 in double and 2e-5 in float; P+ exactly symmetric and positive
// definite (Cholesky). H is random with some columns zero, as the measurement models' are.
template <typename Scalar, int M>
void check_joseph(heliest::test::Rng& rng, double tol, double& worst) {
  using Mat15 = heliest::ins::Matrix15<Scalar>;
  using MatM = Eigen::Matrix<Scalar, M, M>;
  for (int k = 0; k < 20; ++k) {
    Eigen::Matrix<double, 15, 15> L;
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j) L(i, j) = rng.normal();
    const Mat15 P = (L * L.transpose() / 15.0 + Eigen::Matrix<double, 15, 15>::Identity() * 0.1).cast<Scalar>();
    heliest::ins::Jacobian<Scalar, M> H;
    for (int j = 0; j < 15; ++j) {
      const bool zero = rng.uniform() < 0.4;
      for (int i = 0; i < M; ++i) H(i, j) = zero ? Scalar(0) : Scalar(rng.normal());
    }
    Eigen::Matrix<double, M, M> C;
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j) C(i, j) = rng.normal();
    const MatM R = (C * C.transpose() * 0.1 + Eigen::Matrix<double, M, M>::Identity() * 0.05).template cast<Scalar>();
    const MatrixXd Pd = P.template cast<double>(), Hd = H.template cast<double>(), Rd = R.template cast<double>();
    const MatrixXd S = Hd * Pd * Hd.transpose() + Rd;
    MatrixXd Kd = Pd * Hd.transpose() * S.inverse();
    if (k % 2 == 1)
      for (int i = 0; i < Kd.rows(); ++i)
        for (int j = 0; j < M; ++j) Kd(i, j) += 0.3 * rng.normal();
    const Eigen::Matrix<Scalar, 15, M> K = Kd.cast<Scalar>();
    const MatrixXd Kc = K.template cast<double>();
    const MatrixXd IKH = MatrixXd::Identity(15, 15) - Kc * Hd;
    const MatrixXd dense = IKH * Pd * IKH.transpose() + Kc * Rd * Kc.transpose();
    const Mat15 factored = heliest::ins::joseph_update(P, K, H, R);
    double e = 0;
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j)
        e = std::max(e, std::fabs(double(factored(i, j)) - dense(i, j)) / std::sqrt(Pd(i, i) * Pd(j, j)));
    EXPECT_LT(e, tol) << "M " << M << " case " << k << (k % 2 ? " (a wrong gain)" : "");
    EXPECT_EQ(factored, factored.transpose()) << "M " << M << " case " << k;
    EXPECT_EQ(Eigen::LLT<MatrixXd>(factored.template cast<double>()).info(), Eigen::Success)
        << "M " << M << " case " << k;
    worst = std::max(worst, e);
  }
}

TYPED_TEST(InsTransition, JosephByFactorsEqualsTheDenseJosephForAnyGain) {
  using Scalar = TypeParam;
  const double tol = heliest::test::is_float<Scalar> ? 2e-5 : 1e-13;
  heliest::test::Rng rng(11);
  double worst = 0;
  check_joseph<Scalar, 1>(rng, tol, worst);
  check_joseph<Scalar, 3>(rng, tol, worst);
  check_joseph<Scalar, 6>(rng, tol, worst);
  std::printf("worst scaled error %.3g (bound %.3g)\n", worst, tol);
}

}  // namespace
}  // namespace heliest::test

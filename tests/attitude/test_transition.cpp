// Phi (eq. 17) against the matrix exponential of the continuous error dynamics, and Q_k (eq. 19)
// against Van Loan's method, both computed with Eigen's MatrixFunctions module (scaling and squaring
// with Pade approximants): numerics independent of the closed forms and their series branches.

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "heliest/attitude/process_noise.hpp"
#include "heliest/attitude/transition.hpp"
#include "support.hpp"
#include "support/edge_cases.hpp"

namespace heliest::test {
namespace {

using heliest::test::Rng;
using Mat6d = Eigen::Matrix<double, 6, 6>;

// Continuous error dynamics: d/dt [dtheta; db] = F [dtheta; db] + G n, F = [[ [[w]], -I ], [0, 0]].
Mat6d F_of(const Eigen::Vector3d& w) {
  Mat6d F = Mat6d::Zero();
  F.topLeftCorner<3, 3>() = heliest::skew(w);
  F.topRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
  return F;
}

Mat6d phi_oracle(const Eigen::Vector3d& w, double dt) { return (F_of(w) * dt).exp(); }

// Van Loan (1978): exp([[-F, G Qc G^T], [0, F^T]] dt) = [[., Phi^-1 Q], [0, Phi^T]].
Mat6d q_oracle(const Eigen::Vector3d& w, double dt, double sr, double sw) {
  Eigen::Matrix<double, 12, 12> M = Eigen::Matrix<double, 12, 12>::Zero();
  const Mat6d F = F_of(w);
  Eigen::Matrix<double, 6, 1> qc;
  qc << sr * sr, sr * sr, sr * sr, sw * sw, sw * sw, sw * sw;
  M.topLeftCorner<6, 6>() = -F;
  M.topRightCorner<6, 6>() = qc.asDiagonal();
  M.bottomRightCorner<6, 6>() = F.transpose();
  const Eigen::Matrix<double, 12, 12> E = (M * dt).exp();
  const Mat6d Phi = E.bottomRightCorner<6, 6>().transpose();
  const Mat6d Q = Phi * E.topRightCorner<6, 6>();
  return (Q + Q.transpose()) / 2;
}

// The rates tried: zero, tiny, random up to 35 rad/s of both signs, and the edge-case set.
template <typename Scalar>
std::vector<std::pair<Eigen::Vector3d, double>> cases() {
  Rng rng(7);
  std::vector<std::pair<Eigen::Vector3d, double>> out;
  for (double dt : {0.01, 0.002, 0.1}) {
    out.push_back({Eigen::Vector3d::Zero(), dt});
    out.push_back({rng.unit3() * 1e-9, dt});
    for (int i = 0; i < 40; ++i) out.push_back({rng.unit3() * std::pow(10.0, rng.uniform(-6, std::log10(35.0))), dt});
    out.push_back({Eigen::Vector3d(35, -35, 35) / std::sqrt(3.0), dt});
  }
  // The one edge-case set (support/edge_cases.hpp) as theta = |w| dt: zero, 1e-9, one ulp below and
  // at every series threshold, the quaternion exponential's switches, near pi; each also 1e-6 to
  // either side, since |w| dt recomputed in Scalar moves by an ulp.
  const double dt = 0.01;
  for (const EdgeCase& c : angle_edge_cases<Scalar>())
    for (double f : {1 - 1e-6, 1.0, 1 + 1e-6}) out.push_back({rng.unit3() * (c.value * f / dt), dt});
  return out;
}

template <typename Scalar>
class Transition : public ::testing::Test {};
TYPED_TEST_SUITE(Transition, heliest::test::Scalars, heliest::test::ScalarNames);

template <typename Scalar>
double block_error(const Eigen::Matrix<Scalar, 6, 6>& got, const Mat6d& ref, int r, int c) {
  const Eigen::Matrix3d g = got.template block<3, 3>(r, c).template cast<double>(), e = ref.block<3, 3>(r, c);
  return (g - e).cwiseAbs().maxCoeff() / std::max(e.cwiseAbs().maxCoeff(), 1e-300);
}

TYPED_TEST(Transition, PhiMatchesMatrixExponential) {
  using S = TypeParam;
  const double tol = heliest::test::is_float<S> ? 3e-6 : 1e-13;
  for (const auto& [w, dt] : cases<S>()) {
    const auto Phi = heliest::attitude_transition<S>(w.template cast<S>(), S(dt));
    const Mat6d ref = phi_oracle(w.template cast<S>().template cast<double>(), double(S(dt)));
    // Theta and Psi blocks separately: each relative to its own size.
    EXPECT_LT(block_error<S>(Phi, ref, 0, 0), tol) << "|w| = " << w.norm() << " dt = " << dt;
    EXPECT_LT(block_error<S>(Phi, ref, 0, 3), tol) << "|w| = " << w.norm() << " dt = " << dt;
    EXPECT_EQ((Phi.template bottomLeftCorner<3, 3>().cwiseAbs().maxCoeff()), S(0));
    EXPECT_TRUE((Phi.template bottomRightCorner<3, 3>().isIdentity(0)));
  }
}

TYPED_TEST(Transition, ProcessNoiseMatchesVanLoan) {
  using S = TypeParam;
  const double tol = heliest::test::is_float<S> ? 2e-5 : 1e-9;
  // Q_k is linear in sigma_r^2 and sigma_w^2: check each part alone at unit intensity, and the paper's.
  const double paper_r = 0.009 * heliest::deg, paper_w = 0.0005012 * heliest::deg;
  for (auto [sr, sw] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{paper_r, paper_w}}) {
    for (const auto& [w, dt] : cases<S>()) {
      const auto Q = heliest::attitude_process_noise<S>(w.template cast<S>(), S(dt), S(sr), S(sw));
      const Mat6d ref = q_oracle(w.template cast<S>().template cast<double>(), double(S(dt)), sr, sw);
      for (int r : {0, 3})
        for (int c : {0, 3}) {
          if (ref.block<3, 3>(r, c).cwiseAbs().maxCoeff() == 0) continue;
          EXPECT_LT(block_error<S>(Q, ref, r, c), tol)
              << "block " << r << c << " |w| = " << w.norm() << " dt = " << dt << " sr = " << sr << " sw = " << sw;
        }
      EXPECT_TRUE((Q - Q.transpose()).cwiseAbs().maxCoeff() == S(0));
    }
  }
}

TYPED_TEST(Transition, PsiIsTheIntegralOfTheta) {
  // eq. 20 by quadrature: composite Simpson of Theta(tau) over [0, dt] (Theta itself from expm).
  using S = TypeParam;
  Rng rng(3);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d w = rng.unit3() * rng.uniform(0, 30);
    const double dt = 0.05;
    const int n = 200;
    Eigen::Matrix3d integral = Eigen::Matrix3d::Zero();
    for (int k = 0; k <= n; ++k) {
      const double c = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      integral += c * (heliest::skew(w) * (dt * k / n)).exp();
    }
    integral *= dt / n / 3;
    const auto Psi = heliest::attitude_Psi<S>(w.template cast<S>(), S(dt));
    EXPECT_LT(heliest::test::rel_error(Psi, integral, 1e-300), heliest::test::is_float<S> ? 1e-5 : 1e-9);
  }
}

}  // namespace
}  // namespace heliest::test

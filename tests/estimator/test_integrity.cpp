// integrity.hpp against an independent oracle: the eigenvalues of the (symmetrised) matrix from
// Eigen's self-adjoint eigensolver. Every corruption is found; every repair leaves a matrix with
// positive eigenvalues and keeps the blocks that were fine.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "heliest/estimator/integrity.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using namespace heliest;

template <typename S>
class Integrity : public ::testing::Test {};
TYPED_TEST_SUITE(Integrity, heliest::test::Scalars, heliest::test::ScalarNames);

template <typename S, int N = 6>
Eigen::Matrix<S, N, N> random_spd(heliest::test::Rng& rng) {
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N * N; ++i) A(i / N, i % N) = rng.normal();
  const Eigen::Matrix<double, N, N> P = A * A.transpose() + 0.1 * Eigen::Matrix<double, N, N>::Identity();
  return P.template cast<S>();
}

template <typename S, int N>
double min_eigenvalue(const Eigen::Matrix<S, N, N>& P) {
  const Eigen::Matrix<double, N, N> d = P.template cast<double>();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>>((d + d.transpose()) / 2).eigenvalues().minCoeff();
}

TYPED_TEST(Integrity, HealthyCovariancesPassUntouched) {
  using S = TypeParam;
  heliest::test::Rng rng(1);
  const Vector6<S> init = Vector6<S>::Constant(S(1));
  for (int i = 0; i < 200; ++i) {
    Matrix6<S> P = random_spd<S>(rng);
    const Matrix6<S> before = P;
    ASSERT_GT(min_eigenvalue(P), 0);
    EXPECT_TRUE(covariance_ok(P));
    EXPECT_EQ(repair_covariance(P, init), repair_none);
    EXPECT_EQ(P, before);
  }
}

// At both sizes the filters use: the decoupled filters' 6 x 6 (two blocks) and the coupled filter's
// 15 x 15 (five), one corruption each time; the repair's result against an eigendecomposition.
template <typename S, int N>
void check_repairs(heliest::test::Rng& rng) {
  using Mat = Eigen::Matrix<S, N, N>;
  Eigen::Matrix<S, N, 1> init;
  for (int i = 0; i < N; ++i) init(i) = S(1e-4) * S(1 + i % 3) * (i % 6 < 3 ? S(1) : S(0.01));
  const S nan = std::numeric_limits<S>::quiet_NaN();
  for (int i = 0; i < 200; ++i) {
    const Mat good = random_spd<S, N>(rng);
    Mat P = good;
    const int kind = i % 5, r = int(rng.next() % N), c = int((r + 1 + rng.next() % (N - 1)) % N);
    if (kind == 0) P(r, c) += S(0.5) * (std::abs(P(r, c)) + S(1));  // asymmetric
    if (kind == 1) P(r, r) = -P(r, r);                              // negative variance
    if (kind == 2) P(r, c) = P(c, r) = nan;                          // NaN
    if (kind == 3) {                                                 // indefinite through a cross term
      P(r, c) = P(c, r) = S(2) * std::sqrt(P(r, r) * P(c, c));
    }
    if (kind == 4) P(r, r) = S(0);                                   // a variance collapsed to zero
    EXPECT_FALSE(covariance_ok(P)) << "N " << N << " kind " << kind;
    const std::uint8_t done = repair_covariance(P, init);
    EXPECT_NE(done, repair_none);
    EXPECT_TRUE(covariance_ok(P)) << "N " << N << " kind " << kind;
    EXPECT_GT(min_eigenvalue(P), 0) << "N " << N << " kind " << kind;
    EXPECT_EQ(P, P.transpose());
    // A block reset is its initial covariance, alone in its rows; a block left as it was is the
    // (symmetrised) original. The first two blocks have a bit each, the coupled filter's later three
    // one between them.
    bool later_reset = false;
    for (int b = 0; b < N / 3; ++b) {
      const Matrix3<S> block = P.template block<3, 3>(3 * b, 3 * b);
      const Matrix3<S> start = init.template segment<3>(3 * b).asDiagonal();
      bool alone = true;
      for (int j = 0; j < N; ++j)
        for (int k = 0; k < 3; ++k) alone = alone && (j / 3 == b || P(3 * b + k, j) == S(0));
      const bool reset = block == start && alone;
      if (b == 0) {
        EXPECT_EQ(reset, (done & repair_reset_first_block) != 0) << "N " << N << " kind " << kind;
      } else if (b == 1) {
        EXPECT_EQ(reset, (done & repair_reset_second_block) != 0) << "N " << N << " kind " << kind;
      }
      later_reset = later_reset || (b >= 2 && reset);
      if (!reset && kind != 0) {
        EXPECT_EQ(block, Matrix3<S>(good.template block<3, 3>(3 * b, 3 * b))) << "N " << N << " block " << b;
      }
    }
    EXPECT_EQ(later_reset, (done & repair_reset_later_block) != 0) << "N " << N << " kind " << kind;
  }
}

TYPED_TEST(Integrity, EveryCorruptionIsFoundAndRepaired) {
  heliest::test::Rng rng(2);
  check_repairs<TypeParam, 6>(rng);
  check_repairs<TypeParam, 15>(rng);
}

// The check's Cholesky against the eigenvalues, at both sizes the filters use (6 and the coupled
// filter's 15): P = V diag(lambda) V^T, V a random rotation, the eigenvalues spread over three decades,
// the smallest +-1e-4 of the largest (clear of the rounding at either precision): the check says
// positive definite exactly when the smallest is positive, and the quick check (no Cholesky factor)
// passes both. Then an infinite entry, off the diagonal and on it, and a NaN fail both checks; a
// correlation above 1 and an asymmetric entry fail the full one.
template <typename S, int N>
void check_against_eigenvalues(heliest::test::Rng& rng) {
  using MatD = Eigen::Matrix<double, N, N>;
  for (int i = 0; i < 100; ++i) {
    MatD A;
    for (int k = 0; k < N * N; ++k) A(k / N, k % N) = rng.normal();
    const MatD V = Eigen::HouseholderQR<MatD>(A).householderQ();
    Eigen::Matrix<double, N, 1> lambda;
    for (int k = 0; k < N; ++k) lambda(k) = std::pow(10.0, -3.0 * double(k) / double(N - 1));
    const bool positive = i % 2 == 0;
    lambda(N - 1) = positive ? 1e-4 : -1e-4;
    const MatD D = V * lambda.asDiagonal() * V.transpose();
    const Eigen::Matrix<S, N, N> P = ((D + D.transpose()) / 2).template cast<S>();
    const Eigen::Matrix<double, N, N> Pd = P.template cast<double>();
    ASSERT_EQ(Eigen::SelfAdjointEigenSolver<MatD>(Pd).eigenvalues().minCoeff() > 0, positive);
    EXPECT_EQ(covariance_ok(P), positive) << "N " << N << ", draw " << i;
    EXPECT_TRUE(covariance_ok(P, CovarianceCheck::quick)) << "the quick check has no factor: N " << N;
    if (!positive) continue;
    Eigen::Matrix<S, N, N> Q = P;
    const int r = int(rng.next() % N), c = int((r + 1 + rng.next() % (N - 1)) % N);
    Q(r, c) = Q(c, r) = std::numeric_limits<S>::infinity();
    EXPECT_FALSE(covariance_ok(Q)) << "an infinite covariance, N " << N;
    Q = P;
    Q(r, r) = std::numeric_limits<S>::infinity();
    EXPECT_FALSE(covariance_ok(Q)) << "an infinite variance, N " << N;
    EXPECT_FALSE(covariance_ok(Q, CovarianceCheck::quick)) << "an infinite variance, N " << N;
    Q = P;
    Q(c, r) = std::numeric_limits<S>::quiet_NaN();  // one entry only: asymmetric and not finite
    EXPECT_FALSE(covariance_ok(Q, CovarianceCheck::quick)) << "a NaN covariance, N " << N;
    Q = P;
    Q(r, c) = Q(c, r) = S(1.01) * std::sqrt(P(r, r) * P(c, c));  // a correlation above 1
    EXPECT_FALSE(covariance_ok(Q)) << "a correlation of 1.01, N " << N;
    Q = P;
    Q(r, c) += S(1e-3) * std::sqrt(P(r, r) * P(c, c));  // asymmetric
    EXPECT_FALSE(covariance_ok(Q)) << "asymmetric, N " << N;
  }
}

TYPED_TEST(Integrity, TheCheckSaysPositiveDefiniteExactlyWhenTheEigenvaluesDo) {
  heliest::test::Rng rng(3);
  check_against_eigenvalues<TypeParam, 6>(rng);
  check_against_eigenvalues<TypeParam, 15>(rng);
}

}  // namespace
}  // namespace heliest::test

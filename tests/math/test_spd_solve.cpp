// solve_columns (math/spd_solve.hpp), the filters' gain solve for their 1x1, 2x2 and 3x3 innovation
// systems: against an independent solve (Gaussian elimination in long double) and against the result of
// Eigen's blocked matrix solve it replaces (LLT::solve with a matrix right-hand side), in float and
// double, on well- and badly-conditioned SPD matrices.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "heliest/math/spd_solve.hpp"
#include "support.hpp"
#include "support/linalg.hpp"

namespace heliest::test {
namespace {

template <typename Scalar>
class SpdSolve : public ::testing::Test {};
TYPED_TEST_SUITE(SpdSolve, Scalars, ScalarNames);

template <typename S, int M>
void check(Rng& rng, double condition) {
  using MatM = Eigen::Matrix<S, M, M>;
  // S = U diag(lambda) U^T with eigenvalues spread over `condition`, U a random rotation (for 2x2 the
  // top-left block of one about z).
  const Eigen::Vector3d axis = M == 3 ? rng.unit3() : Eigen::Vector3d::UnitZ();
  const Eigen::Matrix<double, M, M> U =
      Eigen::AngleAxisd(rng.uniform(0, two_pi), axis).toRotationMatrix().template topLeftCorner<M, M>();
  Eigen::Matrix<double, M, 1> lambda;
  for (int i = 0; i < M; ++i) lambda(i) = std::pow(condition, M == 1 ? 0.0 : double(i) / (M - 1)) * 1e-2;
  MatM Sm = (U * lambda.asDiagonal() * U.transpose()).template cast<S>();
  Sm = ((Sm + Sm.transpose()) / S(2)).eval();
  Eigen::Matrix<S, M, 6> B;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < 6; ++j) B(i, j) = S(rng.normal());
  const Eigen::LLT<MatM> llt(Sm);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Eigen::Matrix<S, M, 6> X = solve_columns(llt, B);
  // Oracle: the exact solution of the rounded system, by elimination in long double.
  const Eigen::Matrix<long double, M, 6> Xl = solve_ld(Sm, B);
  const double eps = std::numeric_limits<S>::epsilon();
  const double err = double((X.template cast<long double>() - Xl).cwiseAbs().maxCoeff() / Xl.cwiseAbs().maxCoeff());
  EXPECT_LT(err, 8 * eps * condition) << M << "x" << M << ", condition " << condition;
  // The replaced blocked solve agrees to rounding.
  const Eigen::Matrix<S, M, 6> old = llt.solve(B);
  const double diff = double((X - old).cwiseAbs().maxCoeff()) / double(old.cwiseAbs().maxCoeff());
  EXPECT_LT(diff, 8 * eps * condition) << M << "x" << M << ", condition " << condition;
}

TYPED_TEST(SpdSolve, MatchesLongDoubleEliminationAndTheBlockedSolve) {
  Rng rng(31);
  for (double condition : {1.0, 10.0, 1e3, 1e5})
    for (int trial = 0; trial < 20; ++trial) {
      check<TypeParam, 1>(rng, condition);
      check<TypeParam, 2>(rng, condition);
      check<TypeParam, 3>(rng, condition);
    }
}

}  // namespace
}  // namespace heliest::test

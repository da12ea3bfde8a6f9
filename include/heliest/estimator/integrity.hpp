#pragma once
// Integrity of a filter's error covariance: the check the Estimator runs after every step, and the
// repair when it fails.
//
// Both filters keep P = [[A, B], [B^T, D]] (6x6: attitude and bias, or position and velocity) and
// symmetrise after every operation, so in exact arithmetic the check never fails. It is there for
// what finite precision, overflow or a wrong configuration can still do: lose symmetry, drive a
// variance to zero or below, or leave an indefinite matrix that a later gain would amplify.
//
// Check (cheap: one 6x6 Cholesky, 6^3/6 multiply-adds): finite, symmetric to a few ulps of the
// largest variance, positive diagonal, LLT succeeds.
// Repair, smallest change first: symmetrise; a diagonal block that is not finite or not positive
// definite is reset to its initial covariance (a fresh start of those three states) and its
// cross-covariance dropped; if the whole is still not positive definite the cross-covariance B is
// dropped (a block-diagonal matrix with positive definite blocks is positive definite).

#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "heliest/common/finite.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// What repair_covariance() changed (bit set = done).
enum CovarianceRepair : std::uint8_t {
  repair_none = 0,
  repair_symmetrised = 1u << 0,
  repair_reset_first_block = 1u << 1,   ///< A (attitude, or position) back to its initial covariance
  repair_reset_second_block = 1u << 2,  ///< D (bias, or velocity) back to its initial covariance
  repair_dropped_cross = 1u << 3,       ///< B set to zero
};

/// True when P is finite, symmetric, with a positive diagonal, and positive definite.
template <typename Scalar, int N>
bool covariance_ok(const Eigen::Matrix<Scalar, N, N>& P) {
  if (!is_finite(P)) return false;
  const Scalar largest = P.diagonal().cwiseAbs().maxCoeff();
  const Scalar tol = Scalar(16) * std::numeric_limits<Scalar>::epsilon() * largest;
  if (!((P - P.transpose()).cwiseAbs().maxCoeff() <= tol)) return false;
  if (!(P.diagonal().minCoeff() > Scalar(0))) return false;
  return Eigen::LLT<Eigen::Matrix<Scalar, N, N>>(P).info() == Eigen::Success;
}

/// Repairs P in place (see the file comment); initial holds the diagonal of the initial covariance
/// (all positive). Returns CovarianceRepair bits; repair_none when P was already fine.
template <typename Scalar>
std::uint8_t repair_covariance(Matrix6<Scalar>& P, const Vector6<Scalar>& initial) {
  if (covariance_ok(P)) return repair_none;
  std::uint8_t done = 0;
  const Matrix6<Scalar> sym = (P + P.transpose()) / Scalar(2);
  if (is_finite(P) && sym != P) done |= repair_symmetrised;
  P = sym;
  for (int b = 0; b < 2; ++b) {
    const Matrix3<Scalar> block = P.template block<3, 3>(3 * b, 3 * b);
    const bool good = is_finite(block) && block.diagonal().minCoeff() > Scalar(0) &&
                      Eigen::LLT<Matrix3<Scalar>>(block).info() == Eigen::Success;
    if (good) continue;
    P.template block<3, 3>(3 * b, 3 * b) = initial.template segment<3>(3 * b).asDiagonal();
    P.template block<3, 3>(3 * b, 3 * (1 - b)).setZero();
    P.template block<3, 3>(3 * (1 - b), 3 * b).setZero();
    done |= b == 0 ? repair_reset_first_block : repair_reset_second_block;
  }
  if (!covariance_ok(P)) {
    P.template topRightCorner<3, 3>().setZero();
    P.template bottomLeftCorner<3, 3>().setZero();
    done |= repair_dropped_cross;
  }
  return done;
}

}  // namespace heliest

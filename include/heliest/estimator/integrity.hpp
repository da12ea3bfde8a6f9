#pragma once
// Integrity of a filter's error covariance: the check the Estimator runs after every step, and the
// repair when it fails.
//
// The decoupled filters keep P = [[A, B], [B^T, D]] (6x6: attitude and bias, or position and
// velocity), the coupled one a 15x15 P of five 3x3 blocks; all symmetrise after every operation, so in exact arithmetic the check never fails. It is there for
// what finite precision, overflow or a wrong configuration can still do: lose symmetry, drive a
// variance to zero or below, or leave an indefinite matrix that a later gain would amplify.
//
// Check: finite with a positive diagonal (the quick check, every step); symmetric to a few ulps of
// the largest variance and every Cholesky pivot positive (the full check, N^3/6 multiply-adds: after
// the steps that fused a measurement, and periodically).
// Repair, smallest change first: symmetrise; a diagonal block that is not finite or not positive
// definite is reset to its initial covariance (a fresh start of those three states) and its
// cross-covariance dropped; if the whole is still not positive definite every block off the diagonal
// (B in the 6x6) is dropped (a block-diagonal matrix with positive definite blocks is positive definite).

#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "heliest/common/finite.hpp"
#include "heliest/math/spd_solve.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

/// What repair_covariance() changed (bit set = done).
enum CovarianceRepair : std::uint8_t {
  repair_none = 0,
  repair_symmetrised = 1u << 0,
  repair_reset_first_block = 1u << 1,   ///< A (attitude, or position) back to its initial covariance
  repair_reset_second_block = 1u << 2,  ///< D (bias, or velocity) back to its initial covariance
  repair_dropped_cross = 1u << 3,       ///< B set to zero (every block off the diagonal)
  repair_reset_later_block = 1u << 4,   ///< a later block of the coupled filter's 15 x 15 P reset
};

/// How much of the check to run. A propagation takes a positive definite P to Phi P Phi^T + Q_d:
/// positive definite again but for rounding, and exactly symmetric (the filters mirror the upper
/// triangle). What it can still do in one step is overflow or collapse a variance. An update
/// subtracts from P. So the Estimator runs the whole check after every step that fused a
/// measurement and every integrity_full_check_steps-th step, and the quick part on the others.
enum class CovarianceCheck : std::uint8_t {
  quick,  ///< every entry finite, every variance positive
  full,   ///< quick, symmetric, and positive definite (the Cholesky factor exists)
};

/// The quick check: every entry of P finite and every diagonal entry positive. NaN fails every
/// comparison (a NaN or infinite variance fails the first test, any other entry is_finite).
template <typename Scalar, int N>
bool covariance_plausible(const Eigen::Matrix<Scalar, N, N>& P) {
  static_assert(N > 0, "a fixed-size covariance");
  const auto d = P.diagonal();
  return d.minCoeff() > Scalar(0) && d.maxCoeff() <= std::numeric_limits<Scalar>::max() && is_finite(P);
}

/// The full check: the quick one; symmetric to 16 ulps of the largest variance; positive definite,
/// every pivot of the Cholesky factor positive (positive_definite, math/spd_solve.hpp).
template <typename Scalar, int N>
bool covariance_ok(const Eigen::Matrix<Scalar, N, N>& P, CovarianceCheck depth = CovarianceCheck::full) {
  if (!covariance_plausible(P)) return false;
  if (depth == CovarianceCheck::quick) return true;
  const Scalar tol = Scalar(16) * std::numeric_limits<Scalar>::epsilon() * P.diagonal().maxCoeff();
  bool symmetric = true;
  for (int j = 1; j < N; ++j)
    for (int i = 0; i < j; ++i) symmetric &= std::abs(P(i, j) - P(j, i)) <= tol;
  if (!symmetric) return false;
  return positive_definite(P);
}

/// Repairs P in place (see the file comment), for any P of 3 x 3 blocks: the decoupled filters'
/// 6 x 6 (two blocks) and the coupled filter's 15 x 15 (five: attitude, velocity, position, gyro and
/// accelerometer bias). initial holds the diagonal of the initial covariance (all positive). Returns
/// CovarianceRepair bits; repair_none when P passed the check of the given depth (a repair, once
/// needed, always ends with the full check). "Dropped cross" keeps the diagonal blocks alone.
template <typename Scalar, int N>
std::uint8_t repair_covariance(Eigen::Matrix<Scalar, N, N>& P, const Eigen::Matrix<Scalar, N, 1>& initial,
                               CovarianceCheck depth = CovarianceCheck::full) {
  static_assert(N % 3 == 0 && N >= 6, "a covariance of 3 x 3 blocks");
  if (covariance_ok(P, depth)) return repair_none;
  std::uint8_t done = 0;
  const Eigen::Matrix<Scalar, N, N> sym = symmetric_part(P);
  if (is_finite(P) && sym != P) done |= repair_symmetrised;
  P = sym;
  for (int b = 0; b < N; b += 3) {
    // A symmetric block with a Cholesky factor has a positive diagonal: no test of its own.
    const Matrix3<Scalar> block = P.template block<3, 3>(b, b);
    if (is_finite(block) && positive_definite(block)) continue;
    P.template middleRows<3>(b).setZero();
    P.template middleCols<3>(b).setZero();
    P.template block<3, 3>(b, b) = initial.template segment<3>(b).asDiagonal();
    done |= b == 0 ? repair_reset_first_block : b == 3 ? repair_reset_second_block : repair_reset_later_block;
  }
  if (!covariance_ok(P)) {
    for (int b = 0; b < N; b += 3)
      for (int c = 0; c < N; c += 3)
        if (c != b) P.template block<3, 3>(b, c).setZero();
    done |= repair_dropped_cross;
  }
  return done;
}

}  // namespace heliest

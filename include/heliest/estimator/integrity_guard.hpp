#pragma once
// The Estimator's integrity guard, run after every step: each filter's nominal state finite, the
// quaternion of unit norm, both P symmetric positive definite (integrity.hpp's check, quick or full
// as the Estimator asks: full after a step that fused a measurement and periodically), else P
// repaired (integrity.hpp's repair) and the quaternion re-normalised. A non-finite nominal state
// (never seen: every update refuses one) cannot be repaired: the Estimator re-initialises.

#include <cmath>
#include <limits>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/common/finite.hpp"
#include "heliest/estimator/integrity.hpp"
#include "heliest/translation/translation_filter.hpp"
#ifndef HELIEST_NO_COUPLED
#include "heliest/ins/ins_filter.hpp"
#endif

namespace heliest {

enum class Integrity : std::uint8_t { fine, repaired, lost };

template <typename Scalar>
Integrity guard_integrity(AttitudeFilter<Scalar>& f, CovarianceCheck depth = CovarianceCheck::full) {
  if (!f.initialised()) return Integrity::fine;
  const Quaternion<Scalar> q = f.quaternion();
  if (!is_finite(q.coeffs()) || !is_finite(f.bias())) return Integrity::lost;
  const bool unit = std::abs(q.norm() - Scalar(1)) <= Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  if (covariance_ok(f.covariance(), depth) && unit) return Integrity::fine;  // P not copied on every step
  Matrix6<Scalar> P = f.covariance();
  const auto& c = f.config();
  repair_covariance(P, initial_diagonal(c.initial_sigma_attitude, c.initial_sigma_bias), depth);
  f.initialise(q.normalized(), f.bias(), P);
  return Integrity::repaired;
}

template <typename Scalar>
Integrity guard_integrity(TranslationFilter<Scalar>& f, CovarianceCheck depth = CovarianceCheck::full) {
  if (!f.initialised()) return Integrity::fine;
  if (!is_finite(f.position()) || !is_finite(f.velocity())) return Integrity::lost;
  if (covariance_ok(f.covariance(), depth)) return Integrity::fine;
  Matrix6<Scalar> P = f.covariance();
  const auto& c = f.config();
  repair_covariance(P, initial_diagonal(c.initial_sigma_position, c.initial_sigma_velocity), depth);
  f.initialise(f.position(), f.velocity(), P);
  return Integrity::repaired;
}

#ifndef HELIEST_NO_COUPLED
/// The coupled filter: the same check and repair (integrity.hpp) on its 15 x 15 P, each of its five
/// 3 x 3 diagonal blocks reset to the configured start where it is not positive definite.
template <typename Scalar>
Integrity guard_integrity(InsFilter<Scalar>& f, CovarianceCheck depth = CovarianceCheck::full) {
  using Mat15 = ins::Matrix15<Scalar>;
  if (!f.initialised()) return Integrity::fine;
  auto x = f.state();
  if (!is_finite(x.q.coeffs()) || !is_finite(x.v) || !is_finite(x.p) || !is_finite(x.gyro_bias) ||
      !is_finite(x.accel_bias))
    return Integrity::lost;
  const bool unit = std::abs(x.q.norm() - Scalar(1)) <= Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  if (covariance_ok(f.covariance(), depth) && unit) return Integrity::fine;
  Mat15 P = f.covariance();
  repair_covariance(P, ins::Vector15<Scalar>(f.initial_covariance().diagonal()), depth);
  x.q = x.q.normalized();
  f.initialise(x, P);
  return Integrity::repaired;
}
#endif

}  // namespace heliest

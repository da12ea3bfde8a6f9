#pragma once
// The Estimator's integrity guard, run after every step: each filter's nominal state finite, the
// quaternion of unit norm, both P symmetric positive definite (integrity.hpp's check), else P
// repaired (integrity.hpp's repair) and the quaternion re-normalised. A non-finite nominal state
// (never seen: every update refuses one) cannot be repaired: the Estimator re-initialises.

#include <cmath>
#include <limits>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/common/finite.hpp"
#include "heliest/estimator/integrity.hpp"
#include "heliest/translation/translation_filter.hpp"

namespace heliest {

enum class Integrity : std::uint8_t { fine, repaired, lost };

template <typename Scalar>
Integrity guard_integrity(AttitudeFilter<Scalar>& f) {
  if (!f.initialised()) return Integrity::fine;
  const Quaternion<Scalar> q = f.quaternion();
  if (!is_finite(q.coeffs()) || !is_finite(f.bias())) return Integrity::lost;
  Matrix6<Scalar> P = f.covariance();
  const bool unit = std::abs(q.norm() - Scalar(1)) <= Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  const auto& c = f.config();
  if (repair_covariance(P, initial_diagonal(c.initial_sigma_attitude, c.initial_sigma_bias)) == repair_none && unit)
    return Integrity::fine;
  f.initialise(q.normalized(), f.bias(), P);
  return Integrity::repaired;
}

template <typename Scalar>
Integrity guard_integrity(TranslationFilter<Scalar>& f) {
  if (!f.initialised()) return Integrity::fine;
  if (!is_finite(f.position()) || !is_finite(f.velocity())) return Integrity::lost;
  Matrix6<Scalar> P = f.covariance();
  const auto& c = f.config();
  if (repair_covariance(P, initial_diagonal(c.initial_sigma_position, c.initial_sigma_velocity)) == repair_none)
    return Integrity::fine;
  f.initialise(f.position(), f.velocity(), P);
  return Integrity::repaired;
}

}  // namespace heliest

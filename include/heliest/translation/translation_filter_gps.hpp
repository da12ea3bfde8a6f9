#pragma once
// heliest::TranslationFilter, the late GPS fixes (included by translation_filter.hpp, which
// declares the class): a position fix, or a position and velocity fix, valid tau seconds ago.
//
// The error dynamics (eq. 5) are linear and input-free, so the prior at the fix is recovered from
// the present one, P_fix = Phi(tau)^-1 (P - Q(tau)) Phi(tau)^-T, updated in Joseph form, and
// carried forward again, P = Phi(tau) P_fix+ Phi(tau)^T + Q(tau); the correction is Phi(tau) times
// the one at the fix. This is exactly what fusing the fix on time and then propagating would have
// given, provided no other update came in between (this filter has no other kind: each fix, with or
// without velocity, is one update).
//
// A fix with velocity is fused as one 6-row update at its time (H = I6) rather than as a position
// update followed by a velocity update: both come from one receiver solution with one time of
// validity, so one update gives one innovation, one NIS (chi-square 6 dof) and one gate and health
// decision per fix. With R block-diagonal the two are the same in exact arithmetic (sequential
// processing of uncorrelated measurement blocks), so nothing is lost by the joint form.

#include "heliest/translation/translation_filter.hpp"

namespace heliest {

template <typename Scalar>
void TranslationFilter<Scalar>::transition(Scalar tau, Mat6& Phi, Mat6& Phi_inv, Mat6& Q) const {
  const Scalar q = config_.sigma_q * config_.sigma_q;
  const Mat3 I = Mat3::Identity();
  Phi = Mat6::Identity(), Phi_inv = Mat6::Identity();
  Phi.template topRightCorner<3, 3>() = I * tau;
  Phi_inv.template topRightCorner<3, 3>() = -I * tau;
  Q << I * (q * tau * tau * tau / Scalar(3)), I * (q * tau * tau / Scalar(2)), I * (q * tau * tau / Scalar(2)),
      I * (q * tau);
}

template <typename Scalar>
UpdateResult<Scalar, 3> TranslationFilter<Scalar>::update_gps_delayed(const Vec3& position_nav,
                                                                      const Vec3& position_at_fix, Scalar tau,
                                                                      Scalar sigma, Scalar sigma_down) {
  UpdateResult<Scalar, 3> r;
  if (!initialised_) return invalid(r, Status::not_initialised);
  if (!is_finite(position_nav) || !is_finite(position_at_fix) || !is_finite(sigma) || !is_finite(sigma_down) ||
      !is_finite(tau))
    return invalid(r, Status::non_finite_input);
  if (!(tau >= Scalar(0))) return invalid(r, Status::bad_dt);
  r.innovation = position_nav - position_at_fix;
  const Mat3 I = Mat3::Identity();
  if (config_.fixed_gain) {
    if (!(tau <= since_fix_)) return invalid(r, Status::stale_sample);  // older than the last fused fix
    const Matrix2<Scalar> Pg = steady_prior(since_fix_ - tau);
    const Scalar S = Pg(0, 0) + config_.sigma_gps * config_.sigma_gps;
    r.S = I * S;
    r.nis = r.innovation.squaredNorm() / S;
    if (gated(r)) return r;
    const Vec3 dr = steady_.K(0) * r.innovation, du = steady_.K(1) * r.innovation;
    motion_.r += dr + du * tau;
    motion_.u += du;
    since_fix_ = tau;
    P_ = per_axis(steady_prior(tau));
    ++counters_.gps.accepted;
    return r;
  }
  Mat6 Phi, Phi_inv, Q;
  transition(tau, Phi, Phi_inv, Q);
  Mat6 Pg = Phi_inv * (P_ - Q) * Phi_inv.transpose();
  Pg = symmetric_part(Pg);
  const Mat3 R = position_noise(sigma, sigma_down);
  r.S = Pg.template topLeftCorner<3, 3>() + R;
  const Eigen::LLT<Mat3> llt(r.S);
  if (llt.info() != Eigen::Success) return invalid(r, Status::singular_innovation);
  r.nis = r.innovation.dot(llt.solve(r.innovation));
  if (gated(r)) return r;
  // K = Pg H^T S^-1 = (S^-1 H Pg)^T, column by column (solve_columns: no blocked solver).
  const Eigen::Matrix<Scalar, 6, 3> K = solve_columns(llt, Eigen::Matrix<Scalar, 3, 6>(Pg.template topRows<3>())).transpose();
  Mat6 P = Phi * joseph(Pg, K, R) * Phi.transpose() + Q;
  P = symmetric_part(P);
  return commit(r, Phi * (K * r.innovation), P);
}

template <typename Scalar>
UpdateResult<Scalar, 6> TranslationFilter<Scalar>::update_gps_fix_delayed(
    const Vec3& position_nav, const Vec3& position_at_fix, const Vec3& velocity_nav, const Vec3& velocity_at_fix,
    Scalar tau, Scalar sigma, Scalar sigma_down, Scalar velocity_sigma) {
  UpdateResult<Scalar, 6> r;
  if (!initialised_) return invalid(r, Status::not_initialised);
  if (!is_finite(position_nav) || !is_finite(position_at_fix) || !is_finite(velocity_nav) ||
      !is_finite(velocity_at_fix) || !is_finite(sigma) || !is_finite(sigma_down) || !is_finite(velocity_sigma) ||
      !is_finite(tau))
    return invalid(r, Status::non_finite_input);
  if (!(tau >= Scalar(0))) return invalid(r, Status::bad_dt);
  if (config_.fixed_gain || !(velocity_sigma > Scalar(0))) return invalid(r, Status::bad_noise);
  r.innovation << position_nav - position_at_fix, velocity_nav - velocity_at_fix;
  Mat6 Phi, Phi_inv, Q;
  transition(tau, Phi, Phi_inv, Q);
  Mat6 Pg = Phi_inv * (P_ - Q) * Phi_inv.transpose();
  Pg = symmetric_part(Pg);
  Mat6 R = Mat6::Zero();
  R.template topLeftCorner<3, 3>() = position_noise(sigma, sigma_down);
  R.template bottomRightCorner<3, 3>().diagonal().setConstant(velocity_sigma * velocity_sigma);
  r.S = symmetric_part(Mat6(Pg + R));
  const Eigen::LLT<Mat6> llt(r.S);
  if (llt.info() != Eigen::Success) return invalid(r, Status::singular_innovation);
  r.nis = r.innovation.dot(llt.solve(r.innovation));
  if (gated(r)) return r;
  // K = Pg S^-1 = (S^-1 Pg)^T (Pg, S symmetric), column by column.
  const Mat6 K = solve_columns(llt, Pg).transpose();
  Mat6 P = Phi * joseph6(Pg, K, R) * Phi.transpose() + Q;
  P = symmetric_part(P);
  return commit(r, Phi * (K * r.innovation), P);
}

}  // namespace heliest

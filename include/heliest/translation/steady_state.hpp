#pragma once
// Steady state of the paper's one-axis translational error filter (section 4, eqs. 5-7).
//
// Error state [delta-r; delta-u] of a double integrator driven by white acceleration noise of
// spectral density Q ((m/s^2)^2/Hz), position measured with noise of spectral density R_c (m^2 s).
//   continuous time: eq. 6 (P) and eq. 7 (K), from Pdot = 0 of the Riccati equation;
//   discrete time:   position fixes of variance sigma^2 every T seconds, the discrete algebraic
//                    Riccati equation solved by doubling (fixed-size, no heap).
// A discrete filter corresponds to R_c = sigma^2 T, and its gain over T tends to eq. 7 as T -> 0.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "heliest/math/types.hpp"
#include <Eigen/LU>  // fixed-size 2x2 inverse

#include "heliest/common/status.hpp"
#include "heliest/math/spd_solve.hpp"

namespace heliest {


template <typename Scalar>
struct ContinuousSteadyState {
  Status status = Status::ok;
  Matrix2<Scalar> P = Matrix2<Scalar>::Zero();  ///< eq. 6: [m^2, m^2/s; m^2/s, m^2/s^2]
  Vector2<Scalar> K = Vector2<Scalar>::Zero();  ///< eq. 7: [sqrt(2) w_n (1/s); w_n^2 (1/s^2)]
  Scalar omega_n = Scalar(0);                   ///< (Q/R_c)^(1/4), rad/s
};

/// Eqs. 6-7. Q: acceleration noise spectral density, R_c: position noise spectral density; both
/// must be finite and positive (Status::bad_noise otherwise).
template <typename Scalar>
ContinuousSteadyState<Scalar> steady_state_translation(Scalar Q, Scalar R_c) {
  ContinuousSteadyState<Scalar> s;
  if (!(Q > Scalar(0) && R_c > Scalar(0) && std::isfinite(Q) && std::isfinite(R_c))) {
    s.status = Status::bad_noise;
    return s;
  }
  const Scalar sqrt2 = std::sqrt(Scalar(2));
  const Scalar q4 = std::sqrt(std::sqrt(Q)), r4 = std::sqrt(std::sqrt(R_c));  // fourth roots
  s.P(0, 0) = sqrt2 * q4 * r4 * r4 * r4;
  s.P(0, 1) = s.P(1, 0) = q4 * q4 * r4 * r4;
  s.P(1, 1) = sqrt2 * q4 * q4 * q4 * r4;
  s.omega_n = q4 / r4;
  s.K << sqrt2 * s.omega_n, s.omega_n * s.omega_n;
  return s;
}

template <typename Scalar>
struct DiscreteSteadyState {
  Status status = Status::ok;
  Matrix2<Scalar> P_prior = Matrix2<Scalar>::Zero();      ///< P_{k/k-1}: just before a fix
  Matrix2<Scalar> P_posterior = Matrix2<Scalar>::Zero();  ///< P_{k/k}: just after it
  Vector2<Scalar> K = Vector2<Scalar>::Zero();            ///< eq. 14: [alpha (1); beta/T (1/s)]
  Scalar S = Scalar(0);                                   ///< innovation variance P_prior(0,0) + sigma^2
  int iterations = 0;                                     ///< doubling steps used (horizon 2^iterations fixes)
};

/// The transition (eq. 5 discretised) and process noise of one interval T of the double integrator:
/// Phi = [[1, T], [0, 1]], Q_k = Q [[T^3/3, T^2/2], [T^2/2, T]] (exact for white acceleration).
template <typename Scalar>
Matrix2<Scalar> double_integrator_noise(Scalar Q, Scalar T) {
  Matrix2<Scalar> Qk;
  Qk << Q * T * T * T / Scalar(3), Q * T * T / Scalar(2), Q * T * T / Scalar(2), Q * T;
  return Qk;
}

/// Steady state of a filter that propagates the double integrator over T and then fuses a position
/// fix of variance sigma2 (m^2). Q as above. Solves P = Phi P Phi^T - Phi P H^T (H P H^T + R)^-1 H P
/// Phi^T + Q_k (H = [1 0], R = sigma2) with the structure-preserving doubling algorithm: step k
/// holds the Riccati solution after 2^k fixes from P = 0, so it converges quadratically and
/// max_iterations bounds the work.
template <typename Scalar>
DiscreteSteadyState<Scalar> steady_state_translation_discrete(Scalar Q, Scalar sigma2, Scalar T,
                                                              int max_iterations = 64) {
  using M2 = Matrix2<Scalar>;
  DiscreteSteadyState<Scalar> s;
  if (!(Q > Scalar(0) && sigma2 > Scalar(0) && T > Scalar(0) && std::isfinite(Q) && std::isfinite(sigma2) &&
        std::isfinite(T))) {
    s.status = Status::bad_noise;
    return s;
  }
  // Dual (filter) form of the control DARE X = A^T X (I + G X)^-1 A + H:
  // A = Phi^T, G = H^T R^-1 H, H_0 = Q_k.
  M2 A;
  A << Scalar(1), Scalar(0), T, Scalar(1);
  M2 G = M2::Zero();
  G(0, 0) = Scalar(1) / sigma2;
  M2 X = double_integrator_noise(Q, T);
  const M2 I = M2::Identity();
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  for (s.iterations = 1; s.iterations <= max_iterations; ++s.iterations) {
    const M2 W = (I + G * X).inverse();
    const M2 AW = A * W;
    const M2 X_next = X + A.transpose() * X * W * A;
    G = G + AW * G * A.transpose();
    A = AW * A;
    const Scalar change = (X_next - X).cwiseAbs().maxCoeff();
    X = (X_next + X_next.transpose()) / Scalar(2);
    if (!(change > Scalar(4) * eps * X.cwiseAbs().maxCoeff())) break;
  }
  if (s.iterations > max_iterations) s.iterations = max_iterations;
  if (!X.allFinite()) {
    s.status = Status::no_steady_state;
    return s;
  }
  s.P_prior = X;
  s.S = X(0, 0) + sigma2;
  s.K = X.col(0) / s.S;
  // Joseph form, as the filter does it: (I - K H) P (I - K H)^T + K R K^T.
  M2 IKH = I;
  IKH.col(0) -= s.K;
  s.P_posterior = IKH * X * IKH.transpose() + s.K * sigma2 * s.K.transpose();
  s.P_posterior = symmetric_part(s.P_posterior);
  return s;
}

}  // namespace heliest

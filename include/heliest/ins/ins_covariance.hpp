#pragma once
// The coupled filter's covariance propagation P <- Phi P Phi^T + Q_d (docs/ins.md, eq. I13), by the
// blocks of Phi (ins_transition.hpp, eqs. I8-I12) and of Q_d (ins_process_noise.hpp, eq. I14).
//
// Phi's bias rows are the identity's, its attitude row has two blocks (Theta, -Psi) and its velocity
// and position rows four full blocks and the diagonal gravity-gradient one. With X = P Phi^T by the
// navigation states' columns (X_j = P Phi_j^T, 15 x 3, j = attitude, velocity, position; P's own
// columns for the biases), P' = Phi X, so that
//   P'_ij = Phi_i X_j           for i, j navigation states (six blocks: i <= j, the others mirrored)
//   P'_jb = (X_j)_b^T           for b a bias (its row of Phi is the identity's)
//   P'_bc = P_bc                for b, c biases,
// Q_d's blocks added where they fall, and the lower triangle copied from the upper one: P' is
// symmetric to the last bit. The products are Eigen's lazy, coefficient-based ones: the blocked
// product kernels they would otherwise take cost a quarter of the filter's compile time and were no
// faster at these sizes (bench_ins). X is by columns, the long side contiguous, on a copy of P with a
// 16th row of zeros, so that Eigen vectorises it.

#include "heliest/ins/ins_process_noise.hpp"
#include "heliest/ins/ins_transition.hpp"
#include "heliest/ins/ins_types.hpp"
#include "heliest/math/spd_solve.hpp"
#include "heliest/math/types.hpp"

namespace heliest {
namespace ins {
namespace detail {

// P with a 16th row of zeros: Eigen vectorises a lazy product down its columns only when their
// length is a multiple of the packet's (2 doubles, 4 floats), which 15 is not.
template <typename Scalar> using Padded = Eigen::Matrix<Scalar, kStates + 1, kStates>;
template <typename Scalar> using PaddedColumns = Eigen::Matrix<Scalar, kStates + 1, 3>;

/// P Phi_t^T (padded): P_t Theta^T + P_g (-Psi)^T.
template <typename Scalar>
PaddedColumns<Scalar> times_attitude_row(const Padded<Scalar>& P, const InsTransition<Scalar>& T) {
  PaddedColumns<Scalar> X;
  X.noalias() = P.template middleCols<3>(kAtt).lazyProduct(T.tt.transpose()) +
                P.template middleCols<3>(kGyroBias).lazyProduct(T.tg.transpose());
  return X;
}

/// P Phi_i^T (padded), Phi_i the velocity or the position row of Phi: its attitude, velocity, gyro and
/// accelerometer bias blocks rt, rv, rg, ra and the diagonal rp of its position block.
template <typename Scalar>
PaddedColumns<Scalar> times_navigation_row(const Padded<Scalar>& P, const Matrix3<Scalar>& rt,
                                           const Matrix3<Scalar>& rv, const Vector3<Scalar>& rp,
                                           const Matrix3<Scalar>& rg, const Matrix3<Scalar>& ra) {
  PaddedColumns<Scalar> X;
  X.noalias() = P.template middleCols<3>(kAtt).lazyProduct(rt.transpose()) +
                P.template middleCols<3>(kVel).lazyProduct(rv.transpose()) +
                P.template middleCols<3>(kGyroBias).lazyProduct(rg.transpose()) +
                P.template middleCols<3>(kAccelBias).lazyProduct(ra.transpose());
  X.noalias() += P.template middleCols<3>(kPos) * rp.asDiagonal();
  return X;
}

/// Phi_t X_j, one 3 x 3 block of P'.
template <typename Scalar>
Matrix3<Scalar> attitude_row_times(const InsTransition<Scalar>& T, const PaddedColumns<Scalar>& X) {
  Matrix3<Scalar> B;
  B.noalias() = T.tt.lazyProduct(X.template middleRows<3>(kAtt)) + T.tg.lazyProduct(X.template middleRows<3>(kGyroBias));
  return B;
}

/// Phi_i X_j for the velocity or the position row Phi_i (blocks as times_navigation_row's).
template <typename Scalar>
Matrix3<Scalar> navigation_row_times(const Matrix3<Scalar>& rt, const Matrix3<Scalar>& rv, const Vector3<Scalar>& rp,
                                     const Matrix3<Scalar>& rg, const Matrix3<Scalar>& ra,
                                     const PaddedColumns<Scalar>& X) {
  Matrix3<Scalar> B;
  B.noalias() = rt.lazyProduct(X.template middleRows<3>(kAtt)) + rv.lazyProduct(X.template middleRows<3>(kVel)) +
                rg.lazyProduct(X.template middleRows<3>(kGyroBias)) +
                ra.lazyProduct(X.template middleRows<3>(kAccelBias)) + rp.asDiagonal() * X.template middleRows<3>(kPos);
  return B;
}

}  // namespace detail

/// Eq. I13: Phi P Phi^T + Q_d, with Phi's zero and identity blocks skipped; exactly symmetric on return.
template <typename Scalar>
Matrix15<Scalar> propagate_covariance(const InsTransition<Scalar>& T, const Matrix15<Scalar>& P,
                                      const InsProcessNoise<Scalar>& Q) {
  using Mat3 = Matrix3<Scalar>;
  detail::Padded<Scalar> Pz;
  Pz.template topRows<kStates>() = P;
  Pz.row(kStates).setZero();
  // X_j = P Phi_j^T.
  const detail::PaddedColumns<Scalar> Xt = detail::times_attitude_row(Pz, T);
  const detail::PaddedColumns<Scalar> Xv = detail::times_navigation_row(Pz, T.vt, T.vv, T.vp, T.vg, T.va);
  const detail::PaddedColumns<Scalar> Xp = detail::times_navigation_row(Pz, T.pt, T.pv, T.pp, T.pg, T.pa);
  // The upper block triangle of the navigation states, P'_ij = Phi_i X_j for i <= j.
  Matrix15<Scalar> N;
  const auto velocity_row_times = [&T](const detail::PaddedColumns<Scalar>& X) {
    return detail::navigation_row_times(T.vt, T.vv, T.vp, T.vg, T.va, X);
  };
  N.template block<3, 3>(kAtt, kAtt) = detail::attitude_row_times(T, Xt) + Q.tt;
  N.template block<3, 3>(kAtt, kVel) = detail::attitude_row_times(T, Xv) + Q.vt.transpose();
  N.template block<3, 3>(kAtt, kPos) = detail::attitude_row_times(T, Xp) + Q.pt.transpose();
  N.template block<3, 3>(kVel, kVel) = velocity_row_times(Xv) + Q.vv;
  N.template block<3, 3>(kVel, kPos) = velocity_row_times(Xp) + Q.pv.transpose();
  N.template block<3, 3>(kPos, kPos) = detail::navigation_row_times(T.pt, T.pv, T.pp, T.pg, T.pa, Xp) + Q.pp;
  // The bias columns: P'_bj = (X_j)_b, transposed into the upper triangle; P's own below them.
  N.template block<3, 6>(kAtt, kGyroBias) = Xt.template middleRows<6>(kGyroBias).transpose();
  N.template block<3, 6>(kVel, kGyroBias) = Xv.template middleRows<6>(kGyroBias).transpose();
  N.template block<3, 6>(kPos, kGyroBias) = Xp.template middleRows<6>(kGyroBias).transpose();
  N.template block<3, 3>(kAtt, kGyroBias) += Q.tg;
  N.template block<3, 3>(kVel, kGyroBias) += Q.vg;
  N.template block<3, 3>(kPos, kGyroBias) += Q.pg;
  N.template block<3, 3>(kVel, kAccelBias) += Q.va;
  N.template block<3, 3>(kPos, kAccelBias) += Q.pa;
  N.template bottomRightCorner<6, 6>() = P.template bottomRightCorner<6, 6>();
  N.template block<3, 3>(kGyroBias, kGyroBias) += Mat3::Identity() * Q.gg;
  N.template block<3, 3>(kAccelBias, kAccelBias) += Mat3::Identity() * Q.aa;
  N.template triangularView<Eigen::StrictlyLower>() = N.transpose();
  return N;
}

/// Eq. I17, the Joseph form (I - K H) P (I - K H)^T + K R K^T for any gain K, through its rank-M
/// factors: A = (I - K H) P = P - K (H P), then A (I - K H)^T = A - (A H^T) K^T, then + (K R) K^T.
/// Products of 15 x 15 x M instead of two dense 15 x 15 x 15 ones (an M-th of the work, or less), and
/// the Joseph form still, not the expanded P - K H P - P H^T K^T + ... whose terms would cancel: for any
/// K the result is the congruence of P plus K R K^T, so an error in K cannot make it indefinite.
/// Exactly symmetric on return (math/spd_solve.hpp symmetric_part).
template <typename Scalar, int M>
Matrix15<Scalar> joseph_update(const Matrix15<Scalar>& P, const Eigen::Matrix<Scalar, kStates, M>& K,
                               const Jacobian<Scalar, M>& H, const Eigen::Matrix<Scalar, M, M>& R) {
  using Gain = Eigen::Matrix<Scalar, kStates, M>;
  Matrix15<Scalar> A = P;
  A.noalias() -= K.lazyProduct(Jacobian<Scalar, M>(H.lazyProduct(P)));
  const Gain AHt = A.lazyProduct(H.transpose());
  Matrix15<Scalar> out = A;
  out.noalias() -= AHt.lazyProduct(K.transpose());
  out.noalias() += Gain(K.lazyProduct(R)).lazyProduct(K.transpose());
  return symmetric_part(out);
}

}  // namespace ins
}  // namespace heliest

#pragma once
// The coupled inertial filter's error state and its fixed-size types (docs/ins.md, section 1).
//
// Error state x (15), true = estimate (+) error:
//   delta-theta (0..2)  attitude, body axes, JPL: q = dq(delta-theta) (x) q_hat (the paper's convention)
//   delta-v     (3..5)  velocity, NED:        v = v_hat + delta-v
//   delta-p     (6..8)  position, NED:        p = p_hat + delta-p
//   delta-b_g   (9..11) gyro bias:            b_g = b_g_hat + delta-b_g
//   delta-b_a   (12..14) accelerometer bias:  b_a = b_a_hat + delta-b_a

#include <Eigen/Core>

namespace heliest {
namespace ins {

inline constexpr int kStates = 15;
inline constexpr int kAtt = 0;   ///< delta-theta
inline constexpr int kVel = 3;   ///< delta-v
inline constexpr int kPos = 6;   ///< delta-p
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;

template <typename Scalar> using Vector15 = Eigen::Matrix<Scalar, kStates, 1>;
template <typename Scalar> using Matrix15 = Eigen::Matrix<Scalar, kStates, kStates>;
/// A measurement Jacobian of M rows over the 15 error states.
template <typename Scalar, int M> using Jacobian = Eigen::Matrix<Scalar, M, kStates>;

}  // namespace ins
}  // namespace heliest

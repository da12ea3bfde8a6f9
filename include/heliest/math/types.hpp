#pragma once
// Fixed-size Eigen types used throughout heliest.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "heliest/common/constants.hpp"

namespace heliest {

template <typename Scalar> using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <typename Scalar> using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
template <typename Scalar> using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar> using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
template <typename Scalar> using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar> using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar> using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
template <typename Scalar> using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;

/// The diagonal of a 6-state filter's initial covariance with sigma_first on the first three
/// states and sigma_second on the last three (each filter's configured start; what the integrity
/// guard resets a damaged block to).
template <typename Scalar>
Vector6<Scalar> initial_diagonal(Scalar sigma_first, Scalar sigma_second) {
  Vector6<Scalar> d;
  d << Vector3<Scalar>::Constant(sigma_first * sigma_first), Vector3<Scalar>::Constant(sigma_second * sigma_second);
  return d;
}

}  // namespace heliest

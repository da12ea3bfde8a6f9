#pragma once
// The scalar types every typed suite runs over, their names, and per-scalar tolerances.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <type_traits>

#include <Eigen/Core>

namespace heliest::test {

using Scalars = ::testing::Types<float, double>;
template <typename S> constexpr bool is_float = std::is_same_v<S, float>;

/// Names the typed-test instantiations "float" and "double".
struct ScalarNames {
  template <typename T>
  static std::string GetName(int) {
    return std::is_same_v<T, float> ? "float" : "double";
  }
};

/// Relative tolerance for comparisons of a float or double computation with a double oracle.
template <typename Scalar> struct Tol;
template <> struct Tol<double> { static constexpr double rel = 1e-12; static constexpr double loose = 1e-9; };
template <> struct Tol<float> { static constexpr double rel = 5e-6; static constexpr double loose = 5e-5; };

/// max |a - b| / max(|b|, floor): a relative error that tolerates zeros in the oracle.
template <typename A, typename B>
double rel_error(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double floor) {
  const Eigen::MatrixXd ad = a.template cast<double>(), bd = b.template cast<double>();
  return (ad - bd).cwiseAbs().maxCoeff() / std::max(bd.cwiseAbs().maxCoeff(), floor);
}

}  // namespace heliest::test

#pragma once
// Small dense linear algebra for oracles, in long double and written out by hand: independent of
// Eigen's decompositions (which the code under test uses) and cheap to compile, unlike instantiating
// Eigen's LU, QR and eigenvalue solvers for every scalar and size.

#include <cmath>
#include <utility>

#include <Eigen/Core>

namespace heliest::test {

template <int N>
using MatrixLd = Eigen::Matrix<long double, N, N>;

/// X = A^-1 B by Gaussian elimination with partial pivoting, in long double.
template <typename DA, typename DB>
Eigen::Matrix<long double, DB::RowsAtCompileTime, DB::ColsAtCompileTime> solve_ld(const Eigen::MatrixBase<DA>& A_in,
                                                                                  const Eigen::MatrixBase<DB>& B_in) {
  Eigen::Matrix<long double, DA::RowsAtCompileTime, DA::ColsAtCompileTime> A = A_in.template cast<long double>();
  Eigen::Matrix<long double, DB::RowsAtCompileTime, DB::ColsAtCompileTime> B = B_in.template cast<long double>();
  const int n = int(A.rows());
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::fabs(A(i, k)) > std::fabs(A(p, k))) p = i;
    if (p != k) {
      A.row(p).swap(A.row(k));
      B.row(p).swap(B.row(k));
    }
    for (int i = k + 1; i < n; ++i) {
      const long double m = A(i, k) / A(k, k);
      A.row(i) -= m * A.row(k);
      B.row(i) -= m * B.row(k);
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    for (int j = k + 1; j < n; ++j) B.row(k) -= A(k, j) * B.row(j);
    B.row(k) /= A(k, k);
  }
  return B;
}

/// Whether a symmetric matrix is positive definite: Cholesky in long double succeeds with every
/// pivot above `floor` times the largest diagonal entry.
template <typename D>
bool positive_definite(const Eigen::MatrixBase<D>& P_in, long double floor = 0) {
  Eigen::Matrix<long double, D::RowsAtCompileTime, D::ColsAtCompileTime> L = P_in.template cast<long double>();
  const int n = int(L.rows());
  const long double scale = L.diagonal().maxCoeff();
  for (int j = 0; j < n; ++j) {
    long double d = L(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > floor * scale)) return false;
    L(j, j) = std::sqrt(d);
    for (int i = j + 1; i < n; ++i) {
      long double s = L(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / L(j, j);
    }
  }
  return true;
}

}  // namespace heliest::test

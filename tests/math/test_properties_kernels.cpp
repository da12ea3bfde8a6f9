// Typed property suite, kernels: f1..f5 at the one edge-case set (support/edge_cases.hpp), both sides
// of every threshold, in float and double, against an oracle that shares nothing with the code: the
// integral representation
//   f_n(t) = c_n / (n-1)! * integral_0^1 (1 - s)^(n-1) cos(s t) ds      (c_5 = 2, else 1)
// (termwise, the Beta integral gives the series of kernels.hpp) by Gauss-Legendre quadrature in long
// double, nodes from Newton's method on the Legendre polynomial.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "heliest/math/kernels.hpp"
#include "support.hpp"
#include "support/edge_cases.hpp"

namespace heliest::test {
namespace {

struct GaussLegendre {
  std::vector<long double> x, w;
  explicit GaussLegendre(int n) {
    const long double pi_l = 3.141592653589793238462643383279502884L;
    for (int i = 1; i <= n; ++i) {
      long double z = std::cos(pi_l * (i - 0.25L) / (n + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-21L) break;
      }
      x.push_back(z);
      w.push_back(2 / ((1 - z * z) * dp * dp));
    }
  }
};

long double quadrature_oracle(int n, long double t) {
  static const GaussLegendre gl(20);
  long double fact = 1;
  for (int i = 2; i < n; ++i) fact *= i;  // (n-1)!
  const int panels = 4;
  long double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const long double a = static_cast<long double>(p) / panels, h = 1.0L / panels;
    for (std::size_t i = 0; i < gl.x.size(); ++i) {
      const long double s = a + h / 2 * (gl.x[i] + 1);
      sum += h / 2 * gl.w[i] * std::pow(1 - s, n - 1) * std::cos(s * t);
    }
  }
  return (n == 5 ? 2 : 1) * sum / fact;
}

template <typename S, typename F>
double ulps(F value, long double t, int n) {
  const long double ref = quadrature_oracle(n, t);
  return double(std::fabs((static_cast<long double>(value) - ref) / ref)) / std::numeric_limits<S>::epsilon();
}

template <typename Scalar>
class KernelProperties : public ::testing::Test {};
TYPED_TEST_SUITE(KernelProperties, Scalars, ScalarNames);

TYPED_TEST(KernelProperties, QuadratureOracleIsExact) {
  // The oracle's own check, in closed form where nothing cancels: f1(2) = sin 2 / 2, f2(2) = (1 - cos 2)/4.
  EXPECT_NEAR(double(quadrature_oracle(1, 2.0L)), std::sin(2.0) / 2, 1e-16);
  EXPECT_NEAR(double(quadrature_oracle(2, 2.0L)), (1 - std::cos(2.0)) / 4, 1e-16);
  EXPECT_NEAR(double(quadrature_oracle(5, 0.0L)), 2.0 / 120, 1e-17);
}

template <int N, typename S>
void check_at_edges() {
  for (const EdgeCase& c : kernel_edge_cases<S>()) {
    const S t = S(c.value);
    EXPECT_LT(ulps<S>(kernels::f<N>(t), t, N), 4.0) << "f" << N << " at " << c.name << " (t = " << c.value << ")";
  }
  // Both sides of this kernel's own switch, each branch on its side, and the series also just above:
  // the branches agree where they meet.
  const S th = kernels::SeriesTraits<S>::threshold[N], below = std::nextafter(th, S(0));
  EXPECT_LT(ulps<S>(kernels::series<N>(below), below, N), 4.0) << "series f" << N << " below its threshold";
  EXPECT_LT(ulps<S>(kernels::closed_form<N>(th), th, N), 4.0) << "closed form f" << N << " at its threshold";
  EXPECT_LT(ulps<S>(kernels::series<N>(th), th, N), 4.0) << "series f" << N << " at its threshold";
}

TYPED_TEST(KernelProperties, F1AtEveryEdge) { check_at_edges<1, TypeParam>(); }
TYPED_TEST(KernelProperties, F2AtEveryEdge) { check_at_edges<2, TypeParam>(); }
TYPED_TEST(KernelProperties, F3AtEveryEdge) { check_at_edges<3, TypeParam>(); }
TYPED_TEST(KernelProperties, F4AtEveryEdge) { check_at_edges<4, TypeParam>(); }
TYPED_TEST(KernelProperties, F5AtEveryEdge) { check_at_edges<5, TypeParam>(); }

}  // namespace
}  // namespace heliest::test

// The series/closed-form kernels f1..f5 against an independent long-double oracle: the same
// alternating series summed to convergence in extended precision (it converges for every t, and for
// t <= 4 with little cancellation), evaluated term by term from factorials, not by Horner's rule.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "heliest/math/kernels.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using heliest::kernels::f;

long double oracle(int n, long double t) {
  long double sum = 0, term = 1;
  for (int i = 2; i <= n; ++i) term /= i;  // 1/n!
  for (int k = 0; k < 60; ++k) {
    sum += term;
    term *= -t * t / ((2.0L * k + n + 1) * (2.0L * k + n + 2));
  }
  return n == 5 ? 2 * sum : sum;
}

template <int N, typename Scalar>
double ulp_error(Scalar t) {
  const long double ref = oracle(N, static_cast<long double>(t));
  return static_cast<double>(std::fabs((static_cast<long double>(f<N>(t)) - ref) / ref)) /
         std::numeric_limits<Scalar>::epsilon();
}

template <typename Scalar>
class Kernels : public ::testing::Test {};
TYPED_TEST_SUITE(Kernels, heliest::test::Scalars, heliest::test::ScalarNames);

template <int N, typename Scalar>
void check_kernel() {
  // Dense sweep over [0, 4] plus the tiny arguments where the closed forms fail completely.
  double worst = 0, worst_t = 0;
  for (Scalar t : {Scalar(0), Scalar(1e-30), Scalar(1e-12), Scalar(1e-9), Scalar(1e-6), Scalar(1e-4)}) {
    const double e = ulp_error<N>(t);
    if (e > worst) worst = e, worst_t = t;
  }
  for (int i = 1; i <= 4000; ++i) {
    const Scalar t = Scalar(i * 1e-3);
    const double e = ulp_error<N>(t);
    if (e > worst) worst = e, worst_t = t;
  }
  // A few ulp everywhere: the threshold sits where both branches are accurate.
  EXPECT_LT(worst, 4.0) << "f" << N << " worst at t = " << worst_t;

  // Continuity across the threshold: the two branches agree on both sides of the switch.
  const Scalar th = heliest::kernels::SeriesTraits<Scalar>::threshold[N];
  const Scalar below = std::nextafter(th, Scalar(0));
  const double jump = std::fabs(double(heliest::kernels::closed_form<N>(th)) - double(heliest::kernels::series<N>(below)));
  const double slope_step = std::fabs(double(oracle(N, th) - oracle(N, below)));
  EXPECT_LT(jump, slope_step + 4 * std::numeric_limits<Scalar>::epsilon() * std::fabs(double(oracle(N, th))))
      << "f" << N << " jumps at its threshold " << th;
}

TYPED_TEST(Kernels, F1MatchesExtendedPrecisionSeries) { check_kernel<1, TypeParam>(); }
TYPED_TEST(Kernels, F2MatchesExtendedPrecisionSeries) { check_kernel<2, TypeParam>(); }
TYPED_TEST(Kernels, F3MatchesExtendedPrecisionSeries) { check_kernel<3, TypeParam>(); }
TYPED_TEST(Kernels, F4MatchesExtendedPrecisionSeries) { check_kernel<4, TypeParam>(); }
TYPED_TEST(Kernels, F5MatchesExtendedPrecisionSeries) { check_kernel<5, TypeParam>(); }

TEST(Kernels, ClosedFormsReallyFailNearZero) {
  // Why the series exist: the naive f5 in double has no correct digit at t = 1e-3.
  const double t = 1e-3;
  const double naive = (t * t * t / 3 + 2 * std::sin(t) - 2 * t) / std::pow(t, 5);
  EXPECT_GT(std::fabs(naive - 1.0 / 60) / (1.0 / 60), 1e-2);
  EXPECT_NEAR(f<5>(t), 1.0 / 60 - t * t / 2520 + t * t * t * t / 181440, 1e-17);
}

}  // namespace
}  // namespace heliest::test

// The support shared by the library, the simulator, the tools and the tests: the one angle wrap
// (heliest::wrap_pi, [-pi, pi)), the one random-number generator (heliest_support::Rng) and the one
// number parser (heliest_support/parse.hpp). Oracles: the interval's definition and exact congruence
// (computed in long double), the moments and tail frequencies of the distributions, and texts
// whose number-ness is known.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>

#include "heliest/common/constants.hpp"
#include "heliest/math/euler.hpp"
#include "heliest_support/parse.hpp"
#include "heliest_support/rng.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

// ---- wrap_pi: [-pi, pi), exact --------------------------------------------------------------

template <typename Scalar>
class WrapPi : public ::testing::Test {};
TYPED_TEST_SUITE(WrapPi, Scalars, ScalarNames);

TYPED_TEST(WrapPi, IntervalEdgesAndNeighbours) {
  using S = TypeParam;
  const S p = S(heliest::pi), tp = S(heliest::two_pi);
  // The two edges: +pi is outside (maps to -pi), -pi is inside.
  EXPECT_EQ(heliest::wrap_pi(p), -p);
  EXPECT_EQ(heliest::wrap_pi(-p), -p);
  EXPECT_EQ(heliest::wrap_pi(S(0)), S(0));
  // +-3 pi: odd multiples of pi land on an edge too (within the rounding of 3 pi itself).
  for (S a : {S(3) * p, S(-3) * p, S(5) * p, S(-5) * p}) {
    const S w = heliest::wrap_pi(a);
    EXPECT_GE(w, -p) << a;
    EXPECT_LT(w, p) << a;
    EXPECT_NEAR(std::abs(double(w)), double(p), 8 * std::numeric_limits<S>::epsilon() * double(p)) << a;
  }
  // Inside the interval an angle comes back unchanged, bit for bit: 0, 1e-9 and just inside the edges.
  const S tiny = S(1e-9);
  const S below_pi = std::nextafter(p, S(0)), above_minus_pi = std::nextafter(-p, S(0));
  for (S a : {tiny, -tiny, S(1e-30), below_pi, above_minus_pi, p - S(1e-3), S(-1) * p + S(1e-3)})
    EXPECT_EQ(heliest::wrap_pi(a), a) << a;
  // Just outside: one turn removed exactly.
  for (S a : {std::nextafter(p, S(4)), p + S(1e-3), std::nextafter(-p, S(-4)), -p - S(1e-3)}) {
    const S w = heliest::wrap_pi(a);
    EXPECT_GE(w, -p) << a;
    EXPECT_LT(w, p) << a;
    EXPECT_EQ(static_cast<long double>(w), static_cast<long double>(a) - (a > 0 ? 1 : -1) * static_cast<long double>(tp))
        << a;
  }
}

TYPED_TEST(WrapPi, CongruentAndInsideEverywhere) {
  using S = TypeParam;
  const long double tp = static_cast<long double>(S(heliest::two_pi));
  const S p = S(heliest::pi);
  heliest_support::Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const S a = S((rng.uniform() - 0.5) * (i % 2 ? 40.0 : 1e4));
    const S w = heliest::wrap_pi(a);
    ASSERT_GE(w, -p) << a;
    ASSERT_LT(w, p) << a;
    // a - w is a whole number of turns (of the Scalar's 2 pi), exactly.
    const long double turns = (static_cast<long double>(a) - static_cast<long double>(w)) / tp;
    ASSERT_NEAR(double(turns - std::round(turns)), 0.0, 1e-9) << a;
  }
  EXPECT_TRUE(std::isnan(heliest::wrap_pi(std::numeric_limits<S>::quiet_NaN())));
}

// ---- the one RNG ---------------------------------------------------------------------------

TEST(Rng, UniformIsInsideTheOpenIntervalWithTheRightMoments) {
  heliest_support::Rng r(3);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u, sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));   // 5 sigma
  EXPECT_NEAR(var, 1.0 / 12, 5 * std::sqrt(1.0 / 180 / n));  // var((u - 1/2)^2) = 1/80 - 1/144 = 1/180
}

TEST(Rng, NormalHasUnitMomentsAndGaussianTails) {
  heliest_support::Rng r(5, 2);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x, sum2 += x * x, sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(double(n)));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96.0 / n));  // var(x^4) = 105 - 9
  const double p2 = std::erfc(2 / std::sqrt(2.0));       // P(|x| > 2) = 0.0455
  EXPECT_NEAR(double(beyond2) / n, p2, 5 * std::sqrt(p2 * (1 - p2) / n));
}

TEST(Rng, SeedsAndStreamsAreReproducibleAndIndependent) {
  heliest_support::Rng a(42, 1), b(42, 1), c(42, 2), d(43, 1);
  std::set<std::uint64_t> firsts;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next();
    ASSERT_EQ(x, b.next());  // same seed and stream: the same sequence
    firsts.insert(x);
  }
  EXPECT_EQ(firsts.size(), 1000u);
  // Other streams and seeds: correlation of the uniforms within 5 sigma of 0.
  heliest_support::Rng a2(42, 1);
  const int n = 100000;
  double sc = 0, sd = 0;
  for (int i = 0; i < n; ++i) {
    const double u = a2.uniform() - 0.5;
    sc += u * (c.uniform() - 0.5), sd += u * (d.uniform() - 0.5);
  }
  const double sigma = 1.0 / 12 / std::sqrt(double(n));
  EXPECT_LT(std::abs(sc / n), 5 * sigma);
  EXPECT_LT(std::abs(sd / n), 5 * sigma);
}

// ---- the one number parser -----------------------------------------------------------------

TEST(Parse, FiniteNumbersOnlyAndTheWholeText) {
  double v = -7;
  for (const char* good : {"0", "1", "-2.5", "1e-9", "3.", ".5", "+4", "1E3", "0x1p-2"}) {
    EXPECT_TRUE(heliest_support::parse_finite(good, v)) << good;
    EXPECT_EQ(v, std::strtod(good, nullptr)) << good;
  }
  v = -7;
  for (const char* bad : {"", " 1", "1 ", "3x", "nan", "NaN", "inf", "-inf", "1e999", "-1e999", "1,5", "--1", "e3"}) {
    EXPECT_FALSE(heliest_support::parse_finite(bad, v)) << bad;
    EXPECT_EQ(v, -7) << bad;  // untouched on failure
  }
}

TEST(Parse, IntegersAndTriples) {
  std::uint64_t n = 9;
  EXPECT_TRUE(heliest_support::parse_u64("0", n));
  EXPECT_EQ(n, 0u);
  EXPECT_TRUE(heliest_support::parse_u64("18446744073709551615", n));
  EXPECT_EQ(n, std::numeric_limits<std::uint64_t>::max());
  n = 9;
  for (const char* bad : {"", "-1", "+1", " 1", "1.0", "1e3", "18446744073709551616", "12a"}) {
    EXPECT_FALSE(heliest_support::parse_u64(bad, n)) << bad;
    EXPECT_EQ(n, 9u) << bad;
  }
  std::int64_t i = 9;
  EXPECT_TRUE(heliest_support::parse_i64("-42", i));
  EXPECT_EQ(i, -42);
  EXPECT_TRUE(heliest_support::parse_i64("9223372036854775807", i));
  EXPECT_EQ(i, std::numeric_limits<std::int64_t>::max());
  EXPECT_TRUE(heliest_support::parse_i64("-9223372036854775807", i));
  EXPECT_EQ(i, -std::numeric_limits<std::int64_t>::max());
  i = 9;
  for (const char* bad : {"", "-", "--1", "+1", " 1", "1.0", "-1e3", "9223372036854775808", "-9223372036854775808"}) {
    EXPECT_FALSE(heliest_support::parse_i64(bad, i)) << bad;
    EXPECT_EQ(i, 9) << bad;
  }
  Eigen::Vector3d x(7, 7, 7);
  EXPECT_TRUE(heliest_support::parse_vec3("1,-2.5,3e-3", x));
  EXPECT_EQ(x, Eigen::Vector3d(1, -2.5, 3e-3));
  x = Eigen::Vector3d(7, 7, 7);
  for (const char* bad : {"", "1,2", "1,2,3,4", "1,2,3,", "1,,3", "1,2,nan", "a,b,c"}) {
    EXPECT_FALSE(heliest_support::parse_vec3(bad, x)) << bad;
    EXPECT_EQ(x, Eigen::Vector3d(7, 7, 7)) << bad;
  }
}

}  // namespace
}  // namespace heliest::test

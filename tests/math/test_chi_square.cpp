// Chi-square quantiles against a published table (Abramowitz and Stegun, table 26.8; NIST/SEMATECH
// e-Handbook 1.3.6.7.4), and the CDF against closed forms.

#include <gtest/gtest.h>

#include <cmath>

#include "heliest/common/chi_square.hpp"

namespace heliest::test {
namespace {

struct Row { double p; int k; double x; };

TEST(ChiSquare, QuantilesMatchPublishedTable) {
  const Row rows[] = {
      {0.95, 1, 3.841}, {0.95, 2, 5.991}, {0.95, 3, 7.815}, {0.95, 6, 12.592}, {0.95, 10, 18.307},
      {0.95, 100, 124.342}, {0.05, 1, 0.00393}, {0.05, 6, 1.635}, {0.05, 100, 77.929},
      {0.999, 1, 10.828}, {0.999, 2, 13.816}, {0.999, 3, 16.266}, {0.975, 6, 14.449}, {0.025, 6, 1.237},
      {0.99, 30, 50.892}, {0.01, 30, 14.953},
  };
  for (const Row& r : rows) {
    const double x = heliest::chi_square_quantile(r.p, r.k);
    EXPECT_NEAR(x, r.x, 0.0006 * std::max(1.0, r.x) + 5e-6) << "p=" << r.p << " k=" << r.k;
  }
}

TEST(ChiSquare, CdfMatchesClosedForms) {
  // k = 2: 1 - exp(-x/2); k = 1: erf(sqrt(x/2)); k = 4: 1 - exp(-x/2)(1 + x/2).
  for (double x : {0.01, 0.5, 1.0, 3.0, 10.0, 40.0}) {
    EXPECT_NEAR(heliest::chi_square_cdf(x, 2), 1 - std::exp(-x / 2), 1e-13);
    EXPECT_NEAR(heliest::chi_square_cdf(x, 1), std::erf(std::sqrt(x / 2)), 1e-13);
    EXPECT_NEAR(heliest::chi_square_cdf(x, 4), 1 - std::exp(-x / 2) * (1 + x / 2), 1e-13);
  }
}

TEST(ChiSquare, LargeDegreesOfFreedomFollowNormalLimit) {
  // Wilson-Hilferty is within 1e-3 relative for k in the thousands (NEES over many runs).
  const int k = 6000;
  const double z = 1.959963984540054;
  const double wh = k * std::pow(1 - 2.0 / (9 * k) + z * std::sqrt(2.0 / (9 * k)), 3);
  EXPECT_NEAR(heliest::chi_square_quantile(0.975, k) / wh, 1.0, 1e-4);
}

TEST(ChiSquare, BadArgumentsGiveNaN) {
  EXPECT_TRUE(std::isnan(heliest::chi_square_quantile(0.0, 3)));
  EXPECT_TRUE(std::isnan(heliest::chi_square_quantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(heliest::chi_square_quantile(0.5, 0)));
}

}  // namespace

namespace {
TEST(ChiSquare, DefaultGateTableMatchesQuantiles) {
  for (int k = 1; k <= 6; ++k) EXPECT_NEAR(heliest::chi_square_999[k], heliest::chi_square_quantile(0.999, k), 1e-9) << k;
}
}  // namespace
}  // namespace heliest::test

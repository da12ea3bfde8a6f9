// The attitude divergence monitor (divergence_monitor.hpp): its average against the closed form of
// an exponential average, and its false-alarm rate on consistent input, measured, against the
// Gamma approximation the documentation quotes; and on an hour's consistent flight, no re-opening.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "heliest/common/chi_square.hpp"
#include "heliest/estimator/divergence_monitor.hpp"
#include "heliest/estimator/estimator.hpp"
#include "sensor_feed.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

TEST(DivergenceMonitor, IsAnExponentialAverageWithWeightOneOverTheWindow) {
  // Constant input x from the start value 1: m_n = x + (1 - x)(1 - 1/w)^n, so the alarm (m > 3)
  // comes first at n = ceil(log((x - 3)/(x - 1)) / log(1 - 1/w)) (hand-derived; x = 5, w = 20: 14).
  DivergenceMonitor<double> m(3.0, 20);
  const double x = 5.0, w = 20.0;
  const int expected = int(std::ceil(std::log((x - 3) / (x - 1)) / std::log(1 - 1 / w)));
  ASSERT_EQ(expected, 14);
  int n = 0;
  while (!m.observe(1, x)) ++n;
  EXPECT_EQ(n + 1, expected);
  EXPECT_NEAR(m.average(1), x + (1 - x) * std::pow(1 - 1 / w, expected), 1e-12);
  EXPECT_EQ(m.average(0), 1.0);  // the other channel is independent
  m.reset();
  EXPECT_EQ(m.average(1), 1.0);
  DivergenceMonitor<double> off(0.0, 20);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(off.observe(0, 100.0));
}

// The stationary law of the average of chi-square(dof)/dof samples, approximated by the Gamma with
// its mean (1) and variance ((2/dof) a / (2 - a)): shape k = dof (2 - a) / (2 a), tail at x
// P(chi2_{2k} > 2 k x).
double gamma_tail(double x, int dof, double window) {
  const double a = 1 / window, k = dof * (2 - a) / (2 * a);
  return 1 - chi_square_cdf(2 * k * x, 2 * k);
}

TEST(DivergenceMonitor, FalseAlarmRateOnConsistentInputMatchesTheGammaApproximation) {
  // 1-dof (compass) NIS samples: squares of standard normals. The rate above 2 is measurable and
  // checks the approximation (it agrees within 30 %); above the limit 3 it is about 1e-9: none
  // expected in the 2e7 samples (at 1e-9 the probability of seeing 3 or more is 1e-6).
  Rng rng(20261215);
  const long n = 20000000;
  DivergenceMonitor<double> m(1e300, 20);  // never alarms: the average is read
  long above2 = 0, above3 = 0;
  for (long i = 0; i < 1000; ++i) m.observe(1, std::pow(rng.normal(), 2));  // to the stationary law
  for (long i = 0; i < n; ++i) {
    m.observe(1, std::pow(rng.normal(), 2));
    above2 += m.average(1) > 2;
    above3 += m.average(1) > 3;
  }
  const double p2 = gamma_tail(2, 1, 20), p3 = gamma_tail(3, 1, 20);
  std::printf("NIS monitor, 1 dof, %ld consistent samples: above 2: %.3g (Gamma %.3g); above 3: %ld (Gamma %.3g per sample)\n",
              n, double(above2) / n, p2, above3, p3);
  EXPECT_NEAR(p3, 1e-9, 0.5e-9);  // the documented figure
  EXPECT_NEAR(double(above2) / n, p2, 0.3 * p2);
  EXPECT_LE(above3, 2);
}

TEST(DivergenceMonitor, AnHourOfConsistentFlightReopensNothing) {
  // 36 000 compass and inclinometer samples on the analytic turn with the paper's noise figures:
  // at 1e-9 per sample a re-opening would be a 4e-5 event.
  SensorFeed feed(77, Eigen::Vector3d(2e-4, -1e-4, 3e-4));
  EstimatorConfig<double> cfg;
  cfg.translation.gravity = kGravity;
  Estimator<double> est(cfg);
  est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
  const int n = 360000;
  for (int k = 1; k <= n; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) est.push(feed.inclinometer<double>(t)), est.push(feed.compass<double>(t));
    if (k % 100 == 0) est.push(feed.gps<double>(t));
    est.step(SensorFeed::us(t));
  }
  const auto& e = est.estimate();
  std::printf("one hour consistent: %u compass and %u inclinometer samples fused, %u attitude re-openings\n",
              e.compass.fused, e.inclinometer.fused, e.attitude_resets);
  EXPECT_GT(e.compass.fused, 35000u);
  EXPECT_EQ(e.attitude_resets, 0u);
  EXPECT_EQ(e.flags_latched & flag_attitude_reset, 0u);
}

}  // namespace
}  // namespace heliest::test

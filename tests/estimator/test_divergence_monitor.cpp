// The attitude divergence monitor (divergence_monitor.hpp): its average against the closed form of
// a moving mean, and its false-alarm rate on consistent input, measured, against the exact
// chi-square tail the documentation quotes; and on an hour's consistent flight, no re-opening.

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

TEST(DivergenceMonitor, IsTheMeanOfTheLastWindowSamples) {
  // From the start (a window full of 1), constant input x: after n < w samples the mean is
  // (n x + (w - n)) / w, so the alarm (mean > 3) comes first at n = floor(2 w / (x - 1)) + 1
  // (hand-derived; x = 5, w = 40: 21).
  DivergenceMonitor<double> m(3.0, 40);
  int n = 1;
  while (!m.observe(1, 5.0)) ++n;
  EXPECT_EQ(n, 21);
  EXPECT_NEAR(m.average(1), (21 * 5.0 + 19) / 40, 1e-12);
  EXPECT_EQ(m.average(0), 1.0);  // the other channel is independent
  for (int i = 0; i < 40; ++i) m.observe(1, 0.5);  // a whole window later only the new values count
  EXPECT_NEAR(m.average(1), 0.5, 1e-15);
  m.reset();
  EXPECT_EQ(m.average(1), 1.0);
  DivergenceMonitor<double> off(0.0, 40);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(off.observe(0, 100.0));
}

TEST(DivergenceMonitor, FalseAlarmRateOnConsistentInputIsTheChiSquareTail) {
  // Consistent NIS per dof of 1 dof (compass): squares of standard normals. The mean of 40 is
  // chi2_40 / 40 exactly, so P(mean > L) = P(chi2_40 > 40 L). Measured at L = 2 (3600 samples
  // expected) against that tail, within 4 standard deviations of the count. Overlapping windows make
  // the samples above a level come in clumps (one excursion lasts several samples), so that
  // deviation is the compound-Poisson one measured from the run lengths, not sqrt(count). At
  // L = 2.5 (10 expected, in two or three excursions) only an upper bound, 4 times the tail, is
  // checked; at the limit 3 the tail is 6.4e-10, so none is expected in 2e7 samples.
  Rng rng(20261215);
  const long n = 20000000;
  DivergenceMonitor<double> m(1e300, 40);  // never alarms: the average is read
  for (int i = 0; i < 40; ++i) m.observe(1, std::pow(rng.normal(), 2));  // a window of real samples
  long above2 = 0, above25 = 0, above3 = 0;
  // The samples above 2 come in excursions (runs) of correlated samples: as a compound Poisson
  // count, the variance of the total is the sum of the squared run lengths.
  double run = 0, sum_run_sq = 0;
  for (long i = 0; i < n; ++i) {
    m.observe(1, std::pow(rng.normal(), 2));
    const double a = m.average(1);
    above2 += a > 2, above25 += a > 2.5, above3 += a > 3;
    if (a > 2) {
      ++run;
    } else if (run > 0) {
      sum_run_sq += run * run;
      run = 0;
    }
  }
  sum_run_sq += run * run;
  const double sd2 = std::sqrt(sum_run_sq) / double(n);
  const double p2 = 1 - chi_square_cdf(80, 40), p25 = 1 - chi_square_cdf(100, 40), p3 = 1 - chi_square_cdf(120, 40);
  std::printf("NIS monitor, 1 dof, window 40, %ld consistent samples: above 2: %.3g (chi-square %.3g), above 2.5: %.3g "
              "(%.3g), above 3: %ld (%.2g per sample)\n",
              n, double(above2) / n, p2, double(above25) / n, p25, above3, p3);
  EXPECT_NEAR(p3, 6.4e-10, 0.1e-10);  // the documented figure
  EXPECT_NEAR(double(above2) / n, p2, 4 * sd2) << "standard deviation of the fraction " << sd2;
  EXPECT_LT(double(above25) / n, 4 * p25);
  EXPECT_LE(above3, 2);
}

TEST(DivergenceMonitor, AnHourOfConsistentFlightReopensNothing) {
  // 36 000 compass and inclinometer samples on the analytic turn with the paper's noise figures:
  // at 6.4e-10 per compass sample a re-opening would be a 2e-5 event.
  SensorFeed feed(77, Eigen::Vector3d(2e-4, -1e-4, 3e-4));
  EstimatorConfig<double> cfg;
  cfg.translation.gravity = heliest::g0;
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

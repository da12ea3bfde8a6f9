// The Estimator loop: alignment, multi-rate scheduling, late / out-of-order / duplicated / stale
// samples, the delayed GPS fusion against on-time fusion, gaps and bad input.

#include <gtest/gtest.h>

#include "heliest/common/chi_square.hpp"
#include "heliest/estimator/estimator.hpp"
#include "sensor_feed.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using heliest::Status;
using heliest::test::SensorFeed;
using Est = heliest::Estimator<double>;

heliest::EstimatorConfig<double> config() {
  heliest::EstimatorConfig<double> c;
  c.translation.gravity = heliest::g0;
  return c;
}

// Flies `seconds` of the turn with 100 Hz IMU, 10 Hz attitude sensors and 1 Hz GPS. gps_delay_steps
// holds each GPS fix back by that many IMU steps before pushing it (its time tag stays true).
void fly(Est& est, SensorFeed& feed, double seconds, int gps_delay_steps = 0, int first = 1) {
  const int n = int(seconds / feed.dt + 0.5);
  heliest::GpsSample<double> pending;
  int pending_at = -1;
  for (int k = first; k < first + n; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) {
      est.push(feed.inclinometer<double>(t));
      est.push(feed.compass<double>(t));
    }
    if (k % 100 == 0) {
      pending = feed.gps<double>(t - 0.004);  // valid 4 ms before this IMU step
      pending_at = k + gps_delay_steps;
    }
    if (k == pending_at) est.push(pending), pending_at = -1;
    est.step(SensorFeed::us(t));
  }
}

TEST(Estimator, AlignsFromAttitudeSensorsThenStartsOnTheFirstFix) {
  SensorFeed feed(1, Eigen::Vector3d::Zero());
  feed.tr.V = 0, feed.tr.Om = 0, feed.tr.climb = 0, feed.tr.roll_amp = 0, feed.tr.pitch_amp = 0;  // hover
  Est est(config());
  EXPECT_EQ(est.mode(), heliest::EstimatorMode::waiting_for_attitude);
  est.push(feed.imu<double>(1));
  est.step(SensorFeed::us(0.01));
  EXPECT_EQ(est.estimate().imu.unused, 1u);
  est.push(feed.inclinometer<double>(0.01));
  est.step(SensorFeed::us(0.01));
  EXPECT_EQ(est.mode(), heliest::EstimatorMode::waiting_for_attitude);
  est.push(feed.compass<double>(0.01));
  est.step(SensorFeed::us(0.01));
  EXPECT_EQ(est.mode(), heliest::EstimatorMode::waiting_for_position);
  const auto e = est.estimate();
  EXPECT_NEAR(e.euler.phi, feed.tr.euler(0).phi, 0.05);
  est.push(feed.gps<double>(0.01));
  est.push(feed.imu<double>(2));
  est.step(SensorFeed::us(0.02));
  EXPECT_EQ(est.mode(), heliest::EstimatorMode::navigating);
  EXPECT_NEAR((est.estimate().position - feed.tr.position(0.02)).norm(), 0.0, 0.3);
}

TEST(Estimator, MultiRateSchedulingFusesEverySampleOnce) {
  SensorFeed feed(2, Eigen::Vector3d::Zero());
  Est est(config());
  est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
  fly(est, feed, 20.0);
  const auto& e = est.estimate();
  EXPECT_EQ(e.imu.fused, 2000u);
  EXPECT_EQ(e.steps, 2000u);
  EXPECT_EQ(e.inclinometer.fused + e.inclinometer.gated, 200u);
  EXPECT_EQ(e.compass.fused + e.compass.gated, 200u);
  EXPECT_EQ(e.gps.fused + e.gps.gated, 20u);
  EXPECT_EQ(e.gps.late, 0u);
  EXPECT_EQ(e.flags_latched & (heliest::flag_samples_dropped | heliest::flag_bad_input), 0u);
  // A sample tagged ahead of the IMU waits for it: pushed now, fused only once the IMU gets there.
  est.push(heliest::CompassSample<double>{SensorFeed::us(20.055), feed.tr.euler(20.055).psi});
  est.push(feed.imu<double>(2001));
  est.step(SensorFeed::us(20.01));
  EXPECT_EQ(est.estimate().compass.fused + est.estimate().compass.gated, 200u);
  for (int k = 2002; k <= 2006; ++k) est.push(feed.imu<double>(k)), est.step(SensorFeed::us(k * feed.dt));
  EXPECT_EQ(est.estimate().compass.fused + est.estimate().compass.gated, 201u);
  EXPECT_LT((est.estimate().position - feed.tr.position(20.06)).norm(), 0.5);
}

TEST(Estimator, LateGpsFixGivesTheSameEstimateAsOnTime) {
  // Same seed, same samples; in one run each fix is pushed 25 IMU steps (250 ms) after its time of
  // validity. After the last fix has been fused in both, the estimates agree to rounding.
  auto run = [](int delay) {
    SensorFeed feed(3, Eigen::Vector3d(1e-3, -2e-3, 5e-4));
    Est est(config());
    est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
    fly(est, feed, 10.3, delay);
    return est.estimate();
  };
  const auto on_time = run(0), late = run(25);
  EXPECT_EQ(on_time.gps.late, 0u);
  EXPECT_EQ(late.gps.late, 10u);
  EXPECT_EQ(late.gps.fused, on_time.gps.fused);
  EXPECT_LT((on_time.position - late.position).norm(), 1e-9);
  EXPECT_LT((on_time.velocity - late.velocity).norm(), 1e-9);
  EXPECT_LT((on_time.translation_variance - late.translation_variance).norm(), 1e-12);
  // And the fix did move the estimate: without GPS the two would differ by far more.
}

TEST(Estimator, OutOfOrderDuplicatedAndStaleSamplesAreCountedNeverFused) {
  SensorFeed feed(4, Eigen::Vector3d::Zero());
  Est est(config());
  est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
  fly(est, feed, 2.0);
  const auto before = est.estimate();
  // An IMU sample repeated, and one from the past.
  auto imu = feed.imu<double>(201);
  est.push(imu);
  est.push(imu);
  auto old_imu = imu;
  old_imu.time_us -= 50000;
  est.push(old_imu);
  // A compass sample fused, then repeated, then one older than the previous.
  const auto c = feed.compass<double>(2.005);
  est.push(c);
  est.push(c);
  est.push(heliest::CompassSample<double>{SensorFeed::us(2.001), 0.0});
  est.step(SensorFeed::us(2.01));
  const auto& e = est.estimate();
  EXPECT_EQ(e.imu.fused, before.imu.fused + 1);
  EXPECT_EQ(e.imu.out_of_order, 2u);
  EXPECT_EQ(e.compass.fused + e.compass.gated, before.compass.fused + before.compass.gated + 1);
  EXPECT_EQ(e.compass.out_of_order, 2u);
  EXPECT_EQ(e.compass.last, Status::out_of_order);
  // A GPS fix newer than the last one but older than max_latency (0.3 s): stale.
  fly(est, feed, 0.5, 0, 202);
  est.push(feed.gps<double>(2.1));
  est.push(feed.imu<double>(252));
  est.step(SensorFeed::us(2.52));
  EXPECT_EQ(est.estimate().gps.stale, 1u);
  EXPECT_EQ(est.estimate().gps.last, Status::stale_sample);
}

TEST(Estimator, BadInputIsCountedAndNeverReachesTheState) {
  SensorFeed feed(5, Eigen::Vector3d::Zero());
  Est est(config());
  est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
  fly(est, feed, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto bad = feed.imu<double>(101);
  bad.delta_theta.x() = nan;
  est.push(bad);
  est.push(heliest::CompassSample<double>{SensorFeed::us(1.01), nan});
  heliest::GpsSample<double> g = feed.gps<double>(1.005);
  g.position.y() = std::numeric_limits<double>::infinity();
  est.push(g);
  est.step(SensorFeed::us(1.01));
  EXPECT_EQ(est.estimate().imu.invalid, 1u);
  // The next good samples carry on (the lost step is bridged), and the bad aiding samples, due
  // once the IMU reaches their time tags, are refused.
  fly(est, feed, 1.0, 0, 102);
  const auto& e = est.estimate();
  EXPECT_EQ(e.imu.invalid, 1u);
  EXPECT_EQ(e.compass.invalid, 1u);
  EXPECT_EQ(e.gps.invalid, 1u);
  EXPECT_NE(e.flags_latched & heliest::flag_bad_input, 0u);
  EXPECT_TRUE(heliest::is_finite(e.attitude.coeffs()) && heliest::is_finite(e.position) && heliest::is_finite(e.velocity));
  EXPECT_LT((e.position - feed.tr.position(2.01)).norm(), 0.5);
}

TEST(Estimator, ShortGapIsBridgedLongGapReinitialises) {
  SensorFeed feed(6, Eigen::Vector3d::Zero());
  Est est(config());
  est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
  fly(est, feed, 1.0);
  // Lose 5 IMU frames (50 ms): bridged.
  for (int k = 101; k <= 105; ++k) feed.imu<double>(k);
  fly(est, feed, 1.0, 0, 106);
  EXPECT_EQ(est.estimate().imu_gaps, 1u);
  EXPECT_EQ(est.mode(), heliest::EstimatorMode::navigating);
  EXPECT_LT(est.estimate().attitude.cast<double>().angle_to(feed.tr.attitude(2.05)), 0.01);
  // Lose 50 frames (0.5 s > max_imu_gap): re-initialise and align again from the sensors.
  for (int k = 206; k <= 255; ++k) feed.imu<double>(k);
  fly(est, feed, 2.0, 0, 256);
  EXPECT_EQ(est.estimate().reinitialisations, 1u);
  EXPECT_NE(est.estimate().flags_latched & heliest::flag_imu_gap, 0u);
  EXPECT_EQ(est.mode(), heliest::EstimatorMode::navigating);
}

TEST(Estimator, FullRingsDropAndCount) {
  heliest::Estimator<double, 4, 2> est(config());
  SensorFeed feed(7, Eigen::Vector3d::Zero());
  int accepted = 0;
  for (int k = 1; k <= 10; ++k) accepted += est.push(feed.imu<double>(k));
  EXPECT_EQ(accepted, 4);
  est.step(SensorFeed::us(0.04));
  EXPECT_EQ(est.estimate().imu.dropped, 6u);
  EXPECT_EQ(est.estimate().imu.received, 10u);
  EXPECT_NE(est.estimate().flags_latched & heliest::flag_samples_dropped, 0u);
}

}  // namespace

namespace {
TEST(Estimator, ReportsEachSensorsNis) {
  SensorFeed feed(8, Eigen::Vector3d::Zero());
  Est est(config());
  est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0));
  // Time-averaged NIS of each sensor from the Estimate: chi-square with 2, 1 and 3 dof when the
  // filters are consistent, so the mean over many samples lies near the dof.
  double sum[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  std::uint32_t seen[3] = {0, 0, 0};
  for (int k = 1; k <= 6000; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) est.push(feed.inclinometer<double>(t)), est.push(feed.compass<double>(t));
    if (k % 100 == 0) est.push(feed.gps<double>(t));
    const auto& e = est.step(SensorFeed::us(t));
    const heliest::SensorStatus* s[3] = {&e.inclinometer, &e.compass, &e.gps};
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t used = s[i]->fused + s[i]->gated;
      if (used != seen[i] && t > 5) sum[i] += s[i]->last_nis, ++n[i];
      seen[i] = used;
    }
  }
  EXPECT_EQ(est.estimate().inclinometer.nis_dof, 2);
  EXPECT_EQ(est.estimate().compass.nis_dof, 1);
  EXPECT_EQ(est.estimate().gps.nis_dof, 3);
  const int dof[3] = {2, 1, 3};
  for (int i = 0; i < 3; ++i) {
    // 95 % interval of the mean of n chi-square(dof) samples.
    const double lo = heliest::chi_square_quantile(0.025, dof[i] * n[i]) / n[i];
    const double hi = heliest::chi_square_quantile(0.975, dof[i] * n[i]) / n[i];
    EXPECT_GT(sum[i] / n[i], lo) << "sensor " << i;
    EXPECT_LT(sum[i] / n[i], hi) << "sensor " << i;
  }
}
}  // namespace
}  // namespace heliest::test

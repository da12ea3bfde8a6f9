// The Estimator without a heading source, with one arriving late, and recovering from large errors
// (issue 13, items 4 and 5). Truths: the analytic flight (raw_feed.hpp) and a spin about a fixed body
// axis (SpinTruth, closed form: R(t) = R0 Rx(angle(t))), sensors from them by rotation matrices and
// white noise; never through the code under test.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "heliest/estimator/estimator.hpp"
#include "raw_feed.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using Est = Estimator<double>;

EstimatorConfig<double> config() {
  EstimatorConfig<double> c = raw_feed_config();
  c.sigma_accelerometer_tilt = 0.01, c.sigma_magnetometer_heading = 0.01;
  return c;
}

/// The angle between the estimate's and the truth's body vertical (the tilt error alone).
double tilt_error(const Quaternion<double>& est, const Quaternion<double>& truth) {
  return std::acos(std::clamp(est.rotation_matrix().col(2).dot(truth.rotation_matrix().col(2)), -1.0, 1.0));
}

/// The heading part of the attitude P: the variance of the rotation about the navigation vertical.
double heading_variance(const Est& est) {
  const Eigen::Vector3d z = est.estimate().attitude.rotation_matrix().col(2);  // nav z in body axes
  return z.dot(est.attitude_filter().covariance().topLeftCorner<3, 3>() * z);
}

TEST(EstimatorRecovery, AlignsTheTiltAloneAndHoldsTheHeadingOnTheGyros) {
  RawFeed rf(31);
  Est est(config());
  for (int k = 1; k <= 2000; ++k) {  // 20 s: IMU and accelerometer, no heading source, no GPS
    const double t = k * rf.feed.dt;
    est.push(rf.feed.imu<double>(k));
    est.push(rf.accelerometer(t));
    est.step(SensorFeed::us(t));
    if (k == 50) {
      EXPECT_EQ(est.mode(), EstimatorMode::waiting_for_attitude);  // waits heading_wait_us (1 s)
    }
    // Nothing observes the heading: its variance stays that of an unknown angle (the bias it learns
    // from the tilt takes only its own small share, 1e-4 of it, back).
    if (k > 300 && k % 100 == 0) {
      EXPECT_GE(heading_variance(est), 0.9999 * std::pow(unobserved_heading_sigma<double>(), 2)) << "t = " << t;
    }
  }
  const Estimate<double>& e = est.estimate();
  EXPECT_EQ(est.mode(), EstimatorMode::waiting_for_position);
  EXPECT_GT(e.steps, 1800u);
  EXPECT_TRUE(e.flags_now & flag_heading_unobserved);
  EXPECT_LT(tilt_error(e.attitude, rf.feed.tr.attitude(20.0)), 0.5 * deg);

  // A magnetometer now: its first sample aligns the heading and leaves the tilt exactly as it was.
  const TimeUs t_last = SensorFeed::us(20.0);
  const Eigen::Vector3d down_before = e.attitude.rotation_matrix().col(2);
  const double roll_before = e.euler.phi, pitch_before = e.euler.theta;
  est.push(MagnetometerSample<double>{t_last, rf.feed.tr.attitude(20.0).rotation_matrix() * kField});
  est.step(t_last);
  EXPECT_LT((est.estimate().attitude.rotation_matrix().col(2) - down_before).norm(), 1e-12);
  EXPECT_NEAR(est.estimate().euler.phi, roll_before, 1e-12);
  EXPECT_NEAR(est.estimate().euler.theta, pitch_before, 1e-12);
  EXPECT_LT(est.estimate().attitude.angle_to(rf.feed.tr.attitude(20.0)), 1 * deg);
  EXPECT_FALSE(est.estimate().flags_now & flag_heading_unobserved);
  EXPECT_NEAR(heading_variance(est), 0.01 * 0.01, 1e-6);
  EXPECT_EQ(est.estimate().attitude_realignments, 0u);  // a late heading is an alignment, not a recovery
  // And it keeps going: fused as usual from then on.
  for (int k = 2001; k <= 3000; ++k) {
    const double t = k * rf.feed.dt;
    est.push(rf.feed.imu<double>(k));
    est.push(rf.accelerometer(t));
    if (k % 2 == 0) est.push(rf.magnetometer(t));
    est.step(SensorFeed::us(t));
  }
  EXPECT_LT(est.estimate().attitude.angle_to(rf.feed.tr.attitude(30.0)), 1 * deg);
  EXPECT_EQ(est.estimate().compass.gated, 0u);
}

TEST(EstimatorRecovery, WaitsForAHeadingWhenToldTo) {
  RawFeed rf(32);
  EstimatorConfig<double> c = config();
  c.heading_wait_us = -1;  // the paper's alignment: both references
  Est est(c);
  for (int k = 1; k <= 500; ++k) {
    est.push(rf.feed.imu<double>(k));
    est.push(rf.accelerometer(k * rf.feed.dt));
    est.step(SensorFeed::us(k * rf.feed.dt));
  }
  EXPECT_EQ(est.mode(), EstimatorMode::waiting_for_attitude);
  EXPECT_EQ(est.estimate().steps, 0u);
}

/// Flies the raw feed (IMU, accelerometer at 100 Hz, magnetometer at 50 Hz, no GPS) from k0 to k1;
/// returns the attitude error at the end.
double fly(Est& est, RawFeed& rf, int k0, int k1, bool magnetometer = true) {
  for (int k = k0; k <= k1; ++k) {
    const double t = k * rf.feed.dt;
    est.push(rf.feed.imu<double>(k));
    est.push(rf.accelerometer(t));
    if (magnetometer && k % 2 == 0) est.push(rf.magnetometer(t));
    est.step(SensorFeed::us(t));
  }
  return est.estimate().attitude.angle_to(rf.feed.tr.attitude(k1 * rf.feed.dt));
}

// Started 150 deg off (and 40 deg of it tilt), the 99.9 % gates reject every reference sample; the
// references, consistent with gravity and the field, outvote the estimate after recovery_after_us
// (2 s) and the attitude is re-aligned: tilt first, then the heading from the next field sample.
TEST(EstimatorRecovery, ReconvergesFrom150DegreesOff) {
  for (const double tilt_part : {0.0, 40.0}) {
    RawFeed rf(33);
    Est est(config());
    const Quaternion<double> truth = rf.feed.tr.attitude(0.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(tilt_part * deg), 0, std::cos(tilt_part * deg));
    // 150 deg about an axis 40 deg off the body vertical (or about the vertical: heading alone).
    const Quaternion<double> q0 = (Quaternion<double>::from_rotation_vector(150 * deg * axis) * truth).normalized();
    ASSERT_GT(q0.angle_to(truth), 149 * deg);
    ASSERT_EQ(est.initialise(q0, Eigen::Vector3d::Zero()), Status::ok);
    const double e1 = fly(est, rf, 1, 100);
    EXPECT_GT(e1, 100 * deg);  // not an update's job: still off after a second
    const double e8 = fly(est, rf, 101, 800);
    const double e20 = fly(est, rf, 801, 2000);
    std::printf("  tilt part %.0f deg: error after 1 s %.1f deg, 8 s %.2f deg, 20 s %.2f deg, realignments %u\n",
                tilt_part, e1 / deg, e8 / deg, e20 / deg, est.estimate().attitude_realignments);
    EXPECT_LT(e8, 2 * deg);
    EXPECT_LT(e20, 1 * deg);
    EXPECT_GE(est.estimate().attitude_realignments, 1u);
    EXPECT_LE(est.estimate().attitude_realignments, 2u);
    EXPECT_TRUE(est.estimate().flags_latched & flag_attitude_realigned);
    EXPECT_FALSE(est.estimate().flags_now & (flag_inclinometer_failed | flag_compass_failed | flag_heading_unobserved));
  }
}

/// A body at rest spinning once about its own x axis: rate a(t)' e_x with a smooth burst of peak
/// `peak` rad/s over [t0, t0 + T]; R(t) = R0 Rx(a(t)) exactly.
struct SpinTruth {
  Quaternion<double> q0 = quaternion_from_euler(Euler<double>{0.1, -0.2, 1.0});
  double t0 = 10, T = 1, peak = 400 * deg;
  double angle(double t) const {
    const double tau = std::clamp(t - t0, 0.0, T);
    return peak * (tau / 2 - T / (4 * pi) * std::sin(2 * pi * tau / T));  // integral of peak sin^2(pi tau / T)
  }
  double rate(double t) const { return t < t0 || t > t0 + T ? 0.0 : peak * std::pow(std::sin(pi * (t - t0) / T), 2); }
  Eigen::Matrix3d C(double t) const {  // nav to body: (R0 Rx)^T = Rx^T C0
    return Eigen::AngleAxisd(angle(t), Eigen::Vector3d::UnitX()).toRotationMatrix().transpose() * q0.rotation_matrix();
  }
  Quaternion<double> attitude(double t) const { return Quaternion<double>::from_rotation_matrix(C(t)); }
};

// A gyro whose range the spin exceeds (100 deg/s, the paper's QRS11): the saturated samples are
// dropped and bridged by the last good one, so the estimate falls far behind the spin; at rest after
// it the references re-align the attitude within seconds.
TEST(EstimatorRecovery, ReconvergesAfterAGyroSaturation) {
  SpinTruth tr;
  Rng rng(34);
  EstimatorConfig<double> c = config();
  c.max_imu_gap_us = 2000000;  // bridged, not re-initialised: the knock is the filter's to recover
  Est est(c);
  const double dt = 0.01, sigma_r = 0.009 * deg, sigma_a = 0.05, sigma_m = 0.002;
  double worst_after_spin = 0, final_error = 0;
  for (int k = 1; k <= 2500; ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    ImuSample<double> s;
    s.time_us = SensorFeed::us(t1), s.dt = dt;
    const double inc = tr.angle(t1) - tr.angle(t0);
    s.delta_theta = Eigen::Vector3d(inc, 0, 0) + sigma_r * std::sqrt(dt) * rng.normal3();
    s.delta_theta = s.delta_theta.cwiseMax(-c.gyro_range_per_axis * dt).cwiseMin(c.gyro_range_per_axis * dt);
    s.delta_velocity = tr.C(t1) * Eigen::Vector3d(0, 0, -g0) * dt;
    est.push(s);
    est.push(AccelerometerSample<double>{s.time_us, tr.C(t1) * Eigen::Vector3d(0, 0, -g0) + sigma_a * rng.normal3()});
    if (k % 2 == 0) est.push(MagnetometerSample<double>{s.time_us, tr.C(t1) * kField + sigma_m * rng.normal3()});
    est.step(s.time_us);
    const double e = est.estimate().attitude.angle_to(tr.attitude(t1));
    if (k == 1000) {
      EXPECT_LT(e, 1 * deg) << "before the spin";
    }
    if (k == 1110) worst_after_spin = e;
    final_error = e;
  }
  std::printf("  error just after the spin %.1f deg, 14 s later %.2f deg; saturated %u, realignments %u\n",
              worst_after_spin / deg, final_error / deg, est.estimate().imu.saturated,
              est.estimate().attitude_realignments);
  EXPECT_GT(est.estimate().imu.saturated, 50u);
  EXPECT_GT(worst_after_spin, 30 * deg);  // the knock happened
  EXPECT_LT(final_error, 1 * deg);
  EXPECT_GE(est.estimate().attitude_realignments, 1u);
}

// No recovery where nothing is wrong: ten minutes of the rolling, pitching flight with consistent
// references re-align nothing and reset nothing.
TEST(EstimatorRecovery, NoRealignmentOnAConsistentRun) {
  RawFeed rf(35);
  Est est(config());
  fly(est, rf, 1, 60000);
  EXPECT_EQ(est.estimate().attitude_realignments, 0u);
  EXPECT_EQ(est.estimate().attitude_resets, 0u);
  EXPECT_FALSE(est.estimate().flags_now & flag_heading_unobserved);
}

// A vibration that leaves the specific force's norm almost untouched (along the body's x axis, level:
// 3 m/s^2 at 13 Hz) leaves each 100 ms window (1.3 cycles of it) a mean of +-0.6 m/s^2 along x:
// 3.6 deg off, gated against a 0.6 deg sigma, consistent in norm (|f| changes by 0.02 m/s^2), for
// as long as it lasts. Their mean is still gravity: nothing may be re-levelled to one of them.
TEST(EstimatorRecovery, AVibrationBurstReLevelsNothing) {
  RawFeed rf(37);
  rf.feed.tr.roll_amp = 0, rf.feed.tr.pitch_amp = 0, rf.feed.tr.roll0 = 0;  // level and still
  rf.sigma_accel = 0.02;
  Est est(config());
  fly(est, rf, 1, 300);  // 3 s aligned and settled
  ASSERT_EQ(est.mode(), EstimatorMode::waiting_for_position);
  for (int k = 301; k <= 1500; ++k) {  // 12 s of vibration
    const double t = k * rf.feed.dt;
    est.push(rf.feed.imu<double>(k));
    AccelerometerSample<double> a = rf.accelerometer(t);
    a.specific_force.x() += 3.0 * std::sin(2 * pi * 13 * t);
    est.push(a);
    if (k % 2 == 0) est.push(rf.magnetometer(t));
    est.step(SensorFeed::us(t));
  }
  EXPECT_EQ(est.estimate().attitude_realignments, 0u);
  EXPECT_LT(tilt_error(est.estimate().attitude, rf.feed.tr.attitude(15.0)), 1 * deg);
}

// Shaken horizontally by 2 g at 1.2 Hz and 1.5 g at 1.5 Hz (a hand, a test stand: the velocity
// stays within +-2.6 m/s) for 30 s while it rolls and pitches: each 100 ms window's mean is up to
// 60 deg off gravity. Low-passed by two stages of 1 s in the gyros' frame, what is left of the shake
// is a / (1 + (2 pi f tau)^2): 0.34 and 0.16 m/s^2, a tilt of 1.98 and 0.95 deg in amplitude, 1.55
// deg RMS together; the estimate, weighting them by their own change, must do at least that well.
// Without the low-pass the windows are weighted down to nothing and the tilt is the gyros' alone.
TEST(EstimatorRecovery, AShakenBodyKeepsItsTiltThroughTheLowPass) {
  double rms[2] = {0, 0};
  for (const bool on : {false, true}) {
    RawFeed rf(47);
    EstimatorConfig<double> c = config();
    c.tilt_lowpass_us = on ? 1000000 : 0;
    Est est(c);
    fly(est, rf, 1, 300);  // 3 s still
    double sum = 0;
    int n = 0;
    for (int k = 301; k <= 3300; ++k) {
      const double t = k * rf.feed.dt, s = t - 3.0;
      const Eigen::Vector3d a_n(2 * g0 * std::sin(2 * pi * 1.2 * s), 1.5 * g0 * std::sin(2 * pi * 1.5 * s), 0);
      est.push(rf.feed.imu<double>(k));
      AccelerometerSample<double> a = rf.accelerometer(t);
      a.specific_force += rf.feed.tr.attitude(t).rotation_matrix() * a_n;
      est.push(a);
      if (k % 2 == 0) est.push(rf.magnetometer(t));
      est.step(SensorFeed::us(t));
      if (k > 800) sum += std::pow(tilt_error(est.estimate().attitude, rf.feed.tr.attitude(t)), 2), ++n;
    }
    rms[on] = std::sqrt(sum / n);
    EXPECT_EQ(est.estimate().attitude_realignments, 0u);
  }
  std::printf("  tilt RMS while shaken: %.3f deg low-passed, %.3f deg without\n", rms[1] / deg, rms[0] / deg);
  EXPECT_LT(rms[1], 1.55 * deg);
  EXPECT_GT(rms[0], 2 * rms[1]);
}

// Rest detection: still, the mean gyro rate of each rest window is the bias (plus the rate noise's
// sigma_r / sqrt(0.5 s) = 2.2e-4 rad/s, inside sigma_zero_rate 0.02 deg/s = 3.5e-4 rad/s). The
// oracle is the feed's own bias. Off, the heading's bias is left to the magnetometer, which
// observes it only as a drift of the heading, slowly.
TEST(EstimatorRest, AtRestTheMeanRateLearnsTheGyroBiasFast) {
  double err_on = 0, err_off = 0;
  for (const bool on : {true, false}) {
    RawFeed rf(43);
    rf.feed.tr.roll_amp = 0, rf.feed.tr.pitch_amp = 0;  // still, tilted by roll0
    // A MEMS accelerometer's noise on the IMU's increments: 0.005 m/s/sqrt(s) is 0.05 m/s^2 per
    // axis per 10 ms sample, inside the detector's 0.3 m/s^2 (the feed's 0.5 m/s^2 is not).
    rf.feed.sigma_q = 0.005;
    EstimatorConfig<double> c = config();
    c.rest_detection = on;
    c.attitude.sigma_zero_rate = 0.02 * deg;
    Est est(c);
    fly(est, rf, 1, 600);  // 6 s: 1 s aligning, then ten rest windows of 0.5 s
    const double e = (est.attitude_filter().bias() - rf.feed.bias).norm();
    (on ? err_on : err_off) = e;
    if (on) {
      EXPECT_GE(est.attitude_filter().counters().zero_rate.accepted, 8u);
    } else {
      EXPECT_EQ(est.attitude_filter().counters().zero_rate.accepted, 0u);
    }
  }
  std::printf("  bias error after 6 s at rest: %.2e rad/s with rest detection, %.2e without\n", err_on, err_off);
  // Ten updates of 3.5e-4 over three axes: 1.9e-4 RMS in norm; 99.9 % of chi(3) is 4.03 sigma/sqrt(3) per axis.
  EXPECT_LT(err_on, 4.03 * 3.5e-4 / std::sqrt(10.0));
  EXPECT_GT(err_off, 2 * err_on);
}

}  // namespace
}  // namespace heliest::test

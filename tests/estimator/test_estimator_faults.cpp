// Faults the Estimator survives (issue 7, part 1), one test each on the analytic turn with the
// paper's noise figures (fault_flight.hpp: invariants after every step, NEES outside the fault).
// Recovery times are stated per test; counters and flags are checked against what was injected.

#include <gtest/gtest.h>

#include <limits>

#include "fault_flight.hpp"

namespace heliest::test {
namespace {

using namespace heliest;
using heliest::test::FaultHooks;
using heliest::test::fault_config;
using heliest::test::fly;
using heliest::test::SensorFeed;

template <typename S>
class Faults : public ::testing::Test {};
TYPED_TEST_SUITE(Faults, heliest::test::Scalars, heliest::test::ScalarNames);

void expect_clean(const heliest::test::FlightResult& r) {
  EXPECT_EQ(r.invariant_failures, 0);
  EXPECT_EQ(r.nees_over, 0) << "max NEES " << r.max_nees_attitude << " / " << r.max_nees_translation;
  EXPECT_GT(r.checks, 100);
  EXPECT_LT(r.frac_3sigma, 0.02);
}

// GPS silent for two minutes: the translational filter coasts on the accelerometers with P growing
// as sigma_q^2 t^3 / 3; the first fix back passes the gate (NIS below the 99.9 % threshold because
// P grew as the error did) and moves the state by at most sqrt(NIS P_ii) per axis (Cauchy-Schwarz on
// dx = P H^T S^-1 z: dx^T P^-1 dx <= z^T S^-1 z), i.e. by what the covariance allows.
TYPED_TEST(Faults, GpsOutageOfTwoMinutesCoastsAndRejoinsWithinItsCovariance) {
  using S = TypeParam;
  SensorFeed feed(11, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  const double off = 20.0, on = 140.0;
  double sigma_end = 0, max_ratio = 0, first_back = -1;
  Vector3<S> before = Vector3<S>::Zero();
  Eigen::Matrix<double, 6, 6> P_before;
  bool timed_out_seen = false;
  FaultHooks<S> h;
  h.gps = [&](double t, GpsSample<S>&) { return t < off || t >= on; };
  // Not excused: coasting is checked too, the covariance has to cover the drift.
  std::uint32_t gated_before = 0;
  h.after_step = [&](double t, const Estimator<S>& e) {
    const auto& es = e.estimate();
    if (t > off + 10 && t < on) timed_out_seen |= (es.flags_now & flag_gps_timeout) != 0;
    if (std::abs(t - (on - 0.01)) < 1e-6) {
      before = es.position;
      P_before = e.translation_filter().covariance().template cast<double>();
      sigma_end = std::sqrt(P_before(0, 0));
      gated_before = es.gps.gated;
    }
    if (std::abs(t - on) < 1e-6) {
      first_back = es.gps.gated == gated_before ? 1.0 : 0.0;
      for (int i = 0; i < 3; ++i) {
        const double jump = std::abs(double(es.position(i) - before(i)));
        max_ratio = std::max(max_ratio, jump / std::sqrt(double(es.gps.last_nis) * P_before(i, i)));
      }
    }
  };
  const auto r = fly(est, feed, on + 10, h);
  heliest::test::print("GPS outage 120 s", r);
  std::printf("  position sigma at the end of the outage %.2f m; first fix NIS %.2f; max |jump| / sqrt(NIS P_ii) %.3f\n",
              sigma_end, double(est.estimate().gps.last_nis), max_ratio);
  expect_clean(r);
  EXPECT_TRUE(timed_out_seen);
  EXPECT_EQ(first_back, 1.0) << "first fix after the outage gated";
  EXPECT_LE(max_ratio, 1.05);  // + the step's own motion (0.2 m) in the difference
  EXPECT_GT(sigma_end, 10.0);  // sigma_q sqrt(t^3/3) = 38 m after 120 s of coasting
  EXPECT_EQ(est.estimate().gps.failures, 0u);
  EXPECT_EQ(est.estimate().flags_now & (flag_gps_timeout | flag_gps_failed), 0u);
}

// Compass, then inclinometers, silent for a minute each: yaw (then tilt) coasts on the gyros and
// rejoins through the gate; both filters stay consistent throughout.
TYPED_TEST(Faults, AttitudeSensorOutagesCoastAndRejoin) {
  using S = TypeParam;
  SensorFeed feed(12, Eigen::Vector3d::Constant(0.02 * heliest::pi / 180));
  Estimator<S> est(fault_config<S>());
  FaultHooks<S> h;
  h.compass = [](double t, CompassSample<S>&) { return t < 10 || t >= 70; };
  h.inclinometer = [](double t, InclinometerSample<S>&) { return t < 80 || t >= 140; };
  double yaw_sigma = 0;
  bool compass_out = false, incl_out = false;
  h.after_step = [&](double t, const Estimator<S>& e) {
    if (std::abs(t - 69.99) < 1e-6) yaw_sigma = std::sqrt(double(e.estimate().attitude_variance(2)));
    if (t > 20 && t < 70) compass_out |= (e.estimate().flags_now & flag_compass_timeout) != 0;
    if (t > 90 && t < 140) incl_out |= (e.estimate().flags_now & flag_inclinometer_timeout) != 0;
  };
  const auto r = fly(est, feed, 150, h);
  heliest::test::print("compass 60 s + inclinometer 60 s outages", r);
  std::printf("  yaw sigma at the end of the compass outage %.3f deg\n", yaw_sigma * 180 / heliest::pi);
  expect_clean(r);
  EXPECT_TRUE(compass_out);
  EXPECT_TRUE(incl_out);
  const auto& e = est.estimate();
  EXPECT_EQ(e.compass.failures + e.inclinometer.failures, 0u);
  EXPECT_EQ(e.flags_now & (flag_compass_timeout | flag_inclinometer_timeout), 0u);
}

// Single outliers: a 30 m GPS jump and 20 deg compass spikes are gated, counted, and change nothing.
TYPED_TEST(Faults, OutliersAreGatedAndCounted) {
  using S = TypeParam;
  SensorFeed feed(13, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  FaultHooks<S> h;
  h.gps = [](double t, GpsSample<S>& g) {
    if (std::abs(t - 30) < 1e-6 || std::abs(t - 45) < 1e-6) g.position.x() += S(30);
    return true;
  };
  int spikes = 0;
  h.compass = [&](double t, CompassSample<S>& c) {
    const double k = std::round(t * 10);
    if (t > 20 && std::fmod(k, 50) == 0) {  // every 5 s
      c.yaw = S(wrap_pi(double(c.yaw) + 20 * heliest::pi / 180));
      ++spikes;
    }
    return true;
  };
  const auto r = fly(est, feed, 60, h);  // no excuse: the outliers must not show in the state
  heliest::test::print("GPS 30 m jumps, compass 20 deg spikes", r);
  expect_clean(r);
  const auto& e = est.estimate();
  EXPECT_EQ(e.gps.gated, 2u);
  EXPECT_GE(e.compass.gated, std::uint32_t(spikes));
  EXPECT_LE(e.compass.gated, std::uint32_t(spikes) + 2);  // + the 0.1 % a consistent sensor is gated
  EXPECT_EQ(e.gps.failures + e.compass.failures, 0u);
}

// A GPS offset by 25 m for 20 s: gated 3 times, marked failed (isolated, still tested), and trusted
// again 2 fixes after the offset ends (recovery within 3 s). The state never follows it.
TYPED_TEST(Faults, PersistentGpsFaultFailsAndRecovers) {
  using S = TypeParam;
  SensorFeed feed(14, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  FaultHooks<S> h;
  h.gps = [](double t, GpsSample<S>& g) {
    if (t >= 20 && t < 40) g.position.y() += S(25);
    return true;
  };
  double failed_at = -1, recovered_at = -1;
  h.after_step = [&](double t, const Estimator<S>& e) {
    const bool failed = e.estimate().flags_now & flag_gps_failed;
    if (failed && failed_at < 0) failed_at = t;
    if (failed_at > 0 && !failed && recovered_at < 0) recovered_at = t;
  };
  const auto r = fly(est, feed, 60, h);
  heliest::test::print("GPS offset 25 m for 20 s", r);
  std::printf("  failed at %.2f s, recovered at %.2f s (offset ended at 40 s)\n", failed_at, recovered_at);
  expect_clean(r);
  const auto& e = est.estimate();
  EXPECT_NEAR(failed_at, 22.0, 0.05);   // the third gated fix (20, 21, 22)
  EXPECT_GE(recovered_at, 40.0);
  EXPECT_LE(recovered_at, 41.05);       // two consistent fixes (40, 41)
  EXPECT_EQ(e.gps.failures, 1u);
  EXPECT_EQ(e.gps.recoveries, 1u);
  // 20 offset fixes + the 2 consistent probes; the 38 clean fixes may each be gated at the 99.9 %
  // gate with probability 1e-3 (0.04 expected, two or more 7e-4): up to 1 more is consistent. (The
  // count is not the same on every compiler: clang's -O1 build gates one clean fix, GCC's -O3 none.)
  EXPECT_GE(e.gps.gated + e.gps.isolated, 20u + 2u);
  EXPECT_LE(e.gps.gated + e.gps.isolated, 20u + 2u + 1u);
  EXPECT_EQ(e.gps.isolated, 2u);
  EXPECT_FALSE(e.gps.failed);
}

// A stuck inclinometer (its last value held for 20 s while the aircraft rolls): without the stuck
// detector its innovations grow until it is gated and failed (it may be let back in while the true
// roll passes the stuck value, and fails again); with the detector it is isolated after
// stuck_after repeats. Either way it is trusted again within 1 s of moving again, and stays so. The
// NEES is excused over the fault and 10 s after (early stuck samples are fused while they pass).
TYPED_TEST(Faults, StuckInclinometerIsRejected) {
  using S = TypeParam;
  for (const bool detector : {false, true}) {
    SensorFeed feed(15, Eigen::Vector3d::Zero());
    EstimatorConfig<S> cfg = fault_config<S>();
    if (detector) cfg.inclinometer_health.stuck_after = 5;
    Estimator<S> est(cfg);
    FaultHooks<S> h;
    InclinometerSample<S> held{};
    h.inclinometer = [&](double t, InclinometerSample<S>& s) {
      if (t < 20 - 1e-9) held = s;
      else if (t < 40 - 1e-9) s.roll = held.roll, s.pitch = held.pitch;
      return true;
    };
    h.excused = [](double t) { return t >= 20 && t < 50; };
    double isolated_at = -1, back_at = -1, isolated_s = 0, isolated_after = 0;
    int not_said_stuck = 0;  // steps while stuck at which the latest outcome is not Status::stuck
    h.after_step = [&](double t, const Estimator<S>& e) {
      const bool iso = e.estimate().flags_now & flag_inclinometer_failed;
      if (detector && t > 20.45 && t < 40 - 1e-9 && e.estimate().inclinometer.last != Status::stuck) ++not_said_stuck;
      if (iso && isolated_at < 0) isolated_at = t;
      if (t >= 40 && !iso && back_at < 0) back_at = t;
      if (iso && t >= 20 && t < 40) isolated_s += 0.01;
      if (iso && t >= 41) isolated_after += 0.01;
    };
    const auto r = fly(est, feed, 60, h);
    heliest::test::print(detector ? "stuck inclinometer, detector on" : "stuck inclinometer, detector off", r);
    const auto& e = est.estimate();
    std::printf("  isolated at %.2f s, for %.1f of the 20 s, trusted again at %.2f s; failures %u, gated %u, stuck %u\n",
                isolated_at, isolated_s, back_at, e.inclinometer.failures, e.inclinometer.gated, e.inclinometer.stuck);
    expect_clean(r);
    EXPECT_GT(isolated_at, 20.0);
    EXPECT_LT(isolated_at, detector ? 20.45 : 25.0);  // detector: the 5th repeat, at 20.4 s
    EXPECT_GT(isolated_s, detector ? 19.5 : 10.0);
    EXPECT_GE(back_at, 40.0);
    EXPECT_LE(back_at, 41.0);
    EXPECT_EQ(isolated_after, 0.0);
    EXPECT_GE(e.inclinometer.failures, 1u);
    if (detector) EXPECT_EQ(e.inclinometer.stuck, 200u - 4u);  // 200 repeats of the 19.9 s value; the first 4 pass
    else EXPECT_GT(e.inclinometer.gated, 5u);
    EXPECT_EQ(not_said_stuck, 0);  // a stuck sample is Status::stuck, not rejected_by_gate
    EXPECT_EQ(e.compass.failures, 0u);
  }
}

// Gyro saturation for 50 ms and an accelerometer beyond range: rejected, counted, bridged like lost
// samples (no re-initialisation); NaN and Inf in every field: rejected and counted, never in the state.
TYPED_TEST(Faults, SaturationAndNonFiniteInputsAreRejected) {
  using S = TypeParam;
  SensorFeed feed(16, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  int saturated = 0, bad_imu = 0, bad_inc = 0, bad_cmp = 0, bad_gps = 0;
  FaultHooks<S> h;
  h.imu = [&](double t, ImuSample<S>& s) {
    if (t > 20 && t < 20.055) s.delta_theta.x() = S(2.0) * s.dt, ++saturated;  // 115 deg/s > 100 deg/s
    if (std::abs(t - 25) < 1e-6) s.delta_velocity.z() = S(-150) * s.dt, ++saturated;  // 15 g
    if (std::abs(t - 30) < 1e-6) s.delta_theta.y() = nan, ++bad_imu;
    if (std::abs(t - 31) < 1e-6) s.delta_velocity.x() = inf, ++bad_imu;
    if (std::abs(t - 32) < 1e-6) s.dt = nan, ++bad_imu;
    return true;
  };
  h.inclinometer = [&](double t, InclinometerSample<S>& s) {
    if (std::abs(t - 33) < 1e-6) s.roll = nan, ++bad_inc;
    if (std::abs(t - 34) < 1e-6) s.pitch = -inf, ++bad_inc;
    return true;
  };
  h.compass = [&](double t, CompassSample<S>& s) {
    if (std::abs(t - 35) < 1e-6) s.yaw = inf, ++bad_cmp;
    return true;
  };
  h.gps = [&](double t, GpsSample<S>& g) {
    if (std::abs(t - 36) < 1e-6) g.position.z() = nan, ++bad_gps;
    if (std::abs(t - 37) < 1e-6) g.sigma = nan, ++bad_gps;
    return true;
  };
  const auto r = fly(est, feed, 50, h);
  heliest::test::print("saturation, NaN, Inf", r);
  expect_clean(r);
  const auto& e = est.estimate();
  EXPECT_EQ(e.imu.saturated, std::uint32_t(saturated));
  EXPECT_EQ(saturated, 6);
  EXPECT_EQ(e.imu.invalid, std::uint32_t(bad_imu));
  EXPECT_EQ(e.inclinometer.invalid, std::uint32_t(bad_inc));
  EXPECT_EQ(e.compass.invalid, std::uint32_t(bad_cmp));
  EXPECT_EQ(e.gps.invalid, std::uint32_t(bad_gps));
  EXPECT_EQ(e.imu_gaps, 2u + 3u);  // one bridged gap per rejected run: saturation x 2, NaN/Inf x 3
  EXPECT_EQ(e.reinitialisations, 0u);
  EXPECT_TRUE(e.flags_latched & flag_imu_saturated);
  EXPECT_TRUE(e.flags_latched & flag_bad_input);
  EXPECT_EQ(e.imu.fused + e.imu.saturated + e.imu.invalid, e.imu.received);
}

// Time tags: duplicated and backwards IMU and aiding samples are counted as out of order, and the
// run stays consistent.
TYPED_TEST(Faults, DuplicatedAndBackwardTimeTagsAreRejected) {
  using S = TypeParam;
  SensorFeed feed(17, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  FaultHooks<S> h;
  int injected = 0;
  h.imu = [&](double t, ImuSample<S>& s) {
    if (std::abs(t - 20) < 1e-6) {
      est.push(s);  // the same sample twice
      ++injected;
    }
    if (std::abs(t - 21) < 1e-6) {
      ImuSample<S> old = s;
      old.time_us -= 50000;  // 50 ms back
      est.push(s);
      s = old;
      ++injected;
    }
    return true;
  };
  h.gps = [&](double t, GpsSample<S>& g) {
    if (std::abs(t - 30) < 1e-6) {
      est.push(g);  // duplicate fix
      ++injected;
    }
    return true;
  };
  const auto r = fly(est, feed, 40, h);
  heliest::test::print("duplicated / backward time tags", r);
  expect_clean(r);
  const auto& e = est.estimate();
  EXPECT_EQ(e.imu.out_of_order, 2u);
  EXPECT_EQ(e.gps.out_of_order, 1u);
  EXPECT_EQ(injected, 3);
}

// An IMU gap beyond max_imu_gap_us (0.5 s of lost frames): flagged, re-initialised, re-aligned from
// the next inclinometer + compass pair and started again at the next GPS fix (within 1.1 s), at
// the velocity carried over the gap; consistent again 2 s after that (the NEES is excused until
// 23 s: the alignment starts from one raw inclinometer and compass sample).
TYPED_TEST(Faults, LongImuGapReinitialisesCleanly) {
  using S = TypeParam;
  SensorFeed feed(18, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  FaultHooks<S> h;
  h.imu = [](double t, ImuSample<S>&) { return !(t > 20 && t <= 20.5); };
  h.excused = [](double t) { return t > 20 && t < 23; };
  double navigating_again = -1;
  h.after_step = [&](double t, const Estimator<S>& e) {
    if (t > 20.5 && navigating_again < 0 && e.mode() == EstimatorMode::navigating) navigating_again = t;
  };
  const auto r = fly(est, feed, 50, h);
  heliest::test::print("IMU gap 0.5 s", r);
  std::printf("  navigating again at %.2f s\n", navigating_again);
  expect_clean(r);
  const auto& e = est.estimate();
  EXPECT_EQ(e.reinitialisations, 1u);
  EXPECT_TRUE(e.flags_latched & flag_imu_gap);
  EXPECT_GT(navigating_again, 20.5);
  EXPECT_LE(navigating_again, 21.6);
}

// A gyro bias step of 0.3 deg/s on x (the bias sigma is 0.1 deg/s at the start and grows by the
// paper's sigma_w only, so the filter's model calls it impossible): the attitude sensors' NIS
// average climbs past attitude_nis_limit, the attitude covariance is re-opened and the bias is
// learned. Stated recovery: bias error inside 3 sigma and 10 % of the jump within 20 s, and the
// NEES inside its bound from 30 s after the jump.
TYPED_TEST(Faults, GyroBiasJumpIsLearned) {
  using S = TypeParam;
  SensorFeed feed(19, Eigen::Vector3d::Zero());
  Estimator<S> est(fault_config<S>());
  FaultHooks<S> h;
  const double jump = 0.3 * heliest::pi / 180;
  bool jumped = false;
  h.imu = [&](double t, ImuSample<S>&) {
    if (t >= 20 && !jumped) feed.bias.x() += jump, jumped = true;  // the feed's true bias
    return true;
  };
  h.excused = [](double t) { return t >= 20 && t < 50; };
  double learned_at = -1, reopened_at = -1;
  h.after_step = [&](double t, const Estimator<S>& e) {
    const double err = std::abs(double(e.estimate().gyro_bias.x()) - feed.bias.x());
    const double sd = std::sqrt(double(e.estimate().attitude_variance(3)));
    if (reopened_at < 0 && e.estimate().attitude_resets > 0) reopened_at = t;
    if (t > 20 && learned_at < 0 && err < 3 * sd && err < 0.1 * jump) learned_at = t;
  };
  const auto r = fly(est, feed, 90, h);
  heliest::test::print("gyro bias jump 0.3 deg/s", r);
  const auto& e = est.estimate();
  std::printf("  covariance re-opened at %.2f s; bias learned (3 sigma, 10 %%) at %.2f s; resets %u, failures %u/%u, "
              "GPS failures %u recoveries %u, translation resets %u\n",
              reopened_at, learned_at, e.attitude_resets, e.inclinometer.failures, e.compass.failures, e.gps.failures,
              e.gps.recoveries, e.translation_resets);
  // The attitude filter is consistent again once the window of the jump is over. The translational
  // filter is not held to its covariance here: until the re-opening, the tilt error of the unknown
  // bias (up to 0.3 deg/s x 10 s) puts gravity into the accelerometers' integral, which its model
  // (the paper's decoupled split, sigma_q only) does not cover: three fixes are gated, the GPS is
  // isolated alone (taken to be at fault) and, the filter being off by more than its gate, is never
  // let back; the position coasts. A known limit, left to the real-sensor work (a reset to GPS
  // after a rejection timeout; issue 14's coupled filter). Here its state must stay finite and sane.
  EXPECT_EQ(r.invariant_failures, 0);
  EXPECT_GT(r.checks, 100);
  EXPECT_LT(r.max_nees_attitude, r.nees_bound);
  EXPECT_GT(reopened_at, 20.0);
  EXPECT_GT(learned_at, 20.0);
  EXPECT_LT(learned_at, 40.0);
  EXPECT_TRUE(e.flags_latched & flag_attitude_reset);
}

// Integrity: noise so large that P overflows to Inf at the first propagation (a finite but absurd
// configuration). After every step the check finds it, resets the attitude block to its initial
// covariance, flags and counts it; the quaternion is never touched by a non-finite gain.
TYPED_TEST(Faults, OverflowingCovarianceIsRepairedAndFlagged) {
  using S = TypeParam;
  SensorFeed feed(20, Eigen::Vector3d::Zero());
  EstimatorConfig<S> cfg = fault_config<S>();
  cfg.attitude.sigma_r = S(std::is_same_v<S, float> ? 1e20 : 1e160);
  Estimator<S> est(cfg);
  FaultHooks<S> h;
  const auto r = fly(est, feed, 2, h, 1e9);  // no NEES: the configuration is the fault
  const auto& e = est.estimate();
  std::printf("absurd gyro noise: %u repairs in %ld steps\n", e.covariance_repairs, r.steps);
  EXPECT_EQ(r.invariant_failures, 0);
  // Every propagation overflows again (the first step after initialise() may not: its rate is
  // held from the sample itself).
  EXPECT_GE(e.covariance_repairs, std::uint32_t(r.steps - 1));
  EXPECT_LE(e.covariance_repairs, std::uint32_t(r.steps));
  EXPECT_TRUE(e.flags_latched & flag_covariance_repaired);
  EXPECT_NEAR(double(e.attitude.norm()), 1.0, 1e-5);
}

// Without faults nothing is flagged and nothing repaired (the checks cost no false alarms).
TYPED_TEST(Faults, CleanFlightRaisesNoFaultFlags) {
  using S = TypeParam;
  SensorFeed feed(21, Eigen::Vector3d::Constant(0.05 * heliest::pi / 180));
  Estimator<S> est(fault_config<S>());
  const auto r = fly(est, feed, 60, FaultHooks<S>());
  heliest::test::print("clean", r);
  expect_clean(r);
  const auto& e = est.estimate();
  EXPECT_EQ(e.covariance_repairs, 0u);
  EXPECT_EQ(e.flags_now | e.flags_latched, 0u) << std::hex << (e.flags_now | e.flags_latched);
  EXPECT_EQ(e.inclinometer.failures + e.compass.failures + e.gps.failures, 0u);
}

}  // namespace
}  // namespace heliest::test

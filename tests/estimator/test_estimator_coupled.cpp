// The Estimator's coupled mode (estimator_coupled.hpp, docs/estimator.md "Two modes"), on the
// analytic turn of flight.hpp with the paper's noise figures (sensor_feed.hpp): the coupled filter's
// 15 error states consistent over a Monte Carlo through the whole loop (its rings, its step history,
// late GPS fixes, the compass), with teeth (a filter that believes its accelerometers ten times
// better fails the same band); late fixes against the same fixes on time; the alignment's hand-over
// at the first fix; the tilt sensor unused unless it is configured as an aid; the accounting.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <deque>

#include "heliest/common/chi_square.hpp"
#include "heliest/estimator/estimator.hpp"
#include "sensor_feed.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using Eigen::Vector3d;
using Vec15 = Eigen::Matrix<double, 15, 1>;

// The coupled mode on the feed's world: a flat Earth, g0, no rotation (flight.hpp, support.hpp).
EstimatorConfig<double> coupled(double s_att0 = 0.01, double s_pos0 = 0.1, double s_vel0 = 0.1) {
  EstimatorConfig<double> c;
  c.filter = FilterMode::coupled;
  c.coupled.nav.flat_gravity = g0;
  c.coupled.nav.earth_rotation = false;
  c.coupled.initial_sigma_accel_bias = 0.01;
  c.coupled.sigma_accel_bias = 1e-5;
  c.attitude.initial_sigma_attitude = s_att0;
  c.attitude.initial_sigma_bias = 0.1 * pi / 180;
  c.translation.initial_sigma_position = s_pos0;
  c.translation.initial_sigma_velocity = s_vel0;
  return c;
}

// The 15 errors (true = estimate (+) error, ins_types.hpp) of the coupled filter against the feed.
Vec15 coupled_error(const Estimator<double>& est, const SensorFeed& feed, double t) {
  const auto& x = est.coupled_filter().state();
  Vec15 d;
  d << feed.tr.attitude(t).small_angle_from(x.q), feed.tr.velocity(t) - x.v, feed.tr.position(t) - x.p,
      feed.bias - x.gyro_bias, -x.accel_bias;
  return d;
}

struct Flown {
  double nees = 0;
  long count = 0;
  double rms_attitude = 0;
  Vec15 error = Vec15::Zero(), sigma = Vec15::Zero();  // at the end
};

// Flies `seconds` of the turn from a start drawn from the initial covariance: IMU at 100 Hz, compass
// and inclinometers at 10 Hz, GPS position at 1 Hz delivered `gps_delay` IMU steps late. NEES of the
// 15 states at 10 Hz after 10 s.
Flown fly(const EstimatorConfig<double>& cfg, int seed, double seconds, int gps_delay, bool truth_start_errors = true) {
  heliest::test::Rng init(7000 + seed);
  SensorFeed feed(900 + seed, init.normal3() * (0.1 * pi / 180));
  Estimator<double> est(cfg);
  const double s_att = cfg.attitude.initial_sigma_attitude, s_pos = cfg.translation.initial_sigma_position,
               s_vel = cfg.translation.initial_sigma_velocity;
  const Vector3d ea = truth_start_errors ? Vector3d(init.normal3() * s_att) : Vector3d::Zero();
  const Vector3d ep = truth_start_errors ? Vector3d(init.normal3() * s_pos) : Vector3d::Zero();
  const Vector3d ev = truth_start_errors ? Vector3d(init.normal3() * s_vel) : Vector3d::Zero();
  EXPECT_EQ(est.initialise(Quaternion<double>::from_rotation_vector(-ea) * feed.tr.attitude(0), feed.tr.position(0) - ep,
                           feed.tr.velocity(0) - ev),
            Status::ok);
  std::deque<std::pair<int, GpsSample<double>>> pending;  // fixes on their way
  Flown r;
  const int n = int(seconds / feed.dt + 0.5);
  for (int k = 1; k <= n; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) est.push(feed.inclinometer<double>(t)), est.push(feed.compass<double>(t));
    if (k % 100 == 0) pending.push_back({k + gps_delay, feed.gps<double>(t)});
    while (!pending.empty() && pending.front().first <= k) est.push(pending.front().second), pending.pop_front();
    est.step(SensorFeed::us(t));
    if (k % 10 == 0 && t > 10.0) {
      const Vec15 d = coupled_error(est, feed, t);
      r.nees += d.dot(est.coupled_filter().covariance().ldlt().solve(d));
      r.rms_attitude += d.head<3>().squaredNorm() / 3;
      ++r.count;
    }
  }
  r.error = coupled_error(est, feed, n * feed.dt);
  r.sigma = est.coupled_filter().covariance().diagonal().cwiseSqrt();
  EXPECT_EQ(est.estimate().mode, EstimatorMode::navigating);
  EXPECT_EQ(est.estimate().attitude_resets + est.estimate().translation_resets + est.estimate().reinitialisations, 0u);
  const auto& g = est.estimate().gps;
  EXPECT_EQ(g.fused + g.gated, g.received);
  if (gps_delay > 0) {
    EXPECT_GT(g.late, 0u);
  }
  // The tilt sensor is not fused in this mode (tilt_aid off): every sample unused, none lost.
  const auto& inc = est.estimate().inclinometer;
  if (!cfg.coupled.tilt_aid) {
    EXPECT_EQ(inc.unused, inc.received);
  } else {
    EXPECT_GT(inc.fused, inc.received * 9 / 10);
  }
  return r;
}

double anees(const EstimatorConfig<double>& cfg, int runs, int gps_delay, double& rms_deg) {
  Flown all;
  for (int run = 0; run < runs; ++run) {
    const Flown r = fly(cfg, run, 40.0, gps_delay);
    all.nees += r.nees, all.count += r.count, all.rms_attitude += r.rms_attitude;
  }
  rms_deg = std::sqrt(all.rms_attitude / all.count) * 180 / pi;
  return all.nees / all.count;
}

// The ANEES of the 15 states over `runs` runs, each a time average of correlated samples: inside the
// 99.9 % chi-square band of 15 x runs degrees of freedom (one independent draw per run, the
// conservative count).
TEST(EstimatorCoupled, TheFifteenStatesAreConsistentThroughTheLoopWithLateFixes) {
  const int runs = 12;
  const double lo = chi_square_quantile(0.0005, 15 * runs) / runs, hi = chi_square_quantile(0.9995, 15 * runs) / runs;
  double rms = 0;
  const double a = anees(coupled(), runs, 25, rms);  // fixes 0.25 s late
  std::printf("  coupled mode, fixes 0.25 s late: ANEES %.2f in [%.2f, %.2f], attitude RMS %.4f deg\n", a, lo, hi, rms);
  EXPECT_GT(a, lo);
  EXPECT_LT(a, hi);
  // Teeth: the same loop with a filter that believes its accelerometers ten times better.
  EstimatorConfig<double> wrong = coupled();
  wrong.translation.sigma_q /= 10;
  double rms_wrong = 0;
  const double aw = anees(wrong, runs, 25, rms_wrong);
  std::printf("  accelerometer noise believed 10x smaller: ANEES %.2f\n", aw);
  EXPECT_GT(aw, hi);
}

// The same flights with the fixes 0.25 s late and on time: the late ones fused through the step
// history leave the estimate within a fraction of its sigma of the on-time one (the compass's
// updates in between make it not exact: eq. I21), where taking them as if on time would not.
TEST(EstimatorCoupled, LateFixesThroughTheHistoryMatchTheSameFixesOnTime) {
  const EstimatorConfig<double> cfg = coupled();
  for (int seed = 0; seed < 3; ++seed) {
    const Flown on = fly(cfg, seed, 30.5, 0), late = fly(cfg, seed, 30.5, 25);  // the last fix in
    const double off = (late.error - on.error).cwiseQuotient(on.sigma).cwiseAbs().maxCoeff();
    std::printf("  seed %d: late against on time %.3f sigmas (ANEES %.2f, %.2f)\n", seed, off, on.nees / on.count,
                late.nees / late.count);
    EXPECT_LT(off, 0.1);
  }
}

// Aligned by the decoupled path from the inclinometers and the compass, the attitude filter runs until
// the first fix, which starts the coupled filter (position at the fix, velocity from it).
TEST(EstimatorCoupled, TheFirstFixAfterTheAlignmentStartsTheCoupledFilter) {
  SensorFeed feed(77, Vector3d::Zero());
  Estimator<double> est(coupled(0.05, 1.0, 0.5));
  ASSERT_EQ(est.config_status(), Status::ok);
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) est.push(feed.inclinometer<double>(t)), est.push(feed.compass<double>(t));
    if (k % 100 == 50) {
      GpsSample<double> g = feed.gps<double>(t);
      g.velocity = feed.tr.velocity(t) + 0.05 * feed.rng.normal3();
      g.velocity_sigma = 0.05;
      est.push(g);
    }
    const auto& e = est.step(SensorFeed::us(t));
    if (k == 40) {
      EXPECT_EQ(e.mode, EstimatorMode::waiting_for_position);
      EXPECT_FALSE(est.coupled_filter().initialised());
    }
  }
  ASSERT_TRUE(est.coupled_filter().initialised());
  const double t = 30.0;
  const auto& e = est.estimate();
  EXPECT_EQ(e.mode, EstimatorMode::navigating);
  const auto& P = est.coupled_filter().covariance();
  const double ea = feed.tr.attitude(t).angle_to(e.attitude), ep = (e.position - feed.tr.position(t)).norm(),
               ev = (e.velocity - feed.tr.velocity(t)).norm();
  const double sa = std::sqrt(P.block<3, 3>(0, 0).trace()), sp = std::sqrt(P.block<3, 3>(6, 6).trace()),
               sv = std::sqrt(P.block<3, 3>(3, 3).trace());
  std::printf("  after the alignment: attitude %.4f deg, position %.3f m, velocity %.3f m/s (sigmas %.4f deg, %.3f m, %.3f m/s)\n",
              ea * 180 / pi, ep, ev, sa * 180 / pi, sp, sv);
  // Each within 4 of its 3-axis sigma (a chi-square(3) beyond 16: 1.1e-3), and the sigmas those of
  // a converged filter (the start's were 0.05 rad, 1 m, 0.5 m/s).
  EXPECT_LT(ea, 4 * sa);
  EXPECT_LT(ep, 4 * sp);
  EXPECT_LT(ev, 4 * sv);
  EXPECT_LT(sa, 0.3 * pi / 180);
  EXPECT_LT(sp, 0.2);
  EXPECT_LT(sv, 0.2);
  EXPECT_FALSE(est.translation_filter().initialised());  // the decoupled mode's, not run
}

// With the tilt aid on, the inclinometers are fused (their gate passes in this feed: they read the
// true angles), and the estimate stays consistent.
TEST(EstimatorCoupled, TheTiltSensorIsAnAidOnlyWhenConfigured) {
  EstimatorConfig<double> cfg = coupled();
  cfg.coupled.tilt_aid = true;
  const Flown r = fly(cfg, 3, 20.0, 0);
  EXPECT_GT(r.count, 0);
}

TEST(EstimatorCoupled, BadFixesAreCountedAndIsolated) {
  SensorFeed feed(5, Vector3d::Zero());
  Estimator<double> est(coupled());
  ASSERT_EQ(est.initialise(feed.tr.attitude(0), feed.tr.position(0), feed.tr.velocity(0)), Status::ok);
  int pushed_bad = 0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) est.push(feed.compass<double>(t));
    if (k % 100 == 0) {
      GpsSample<double> g = feed.gps<double>(t);
      if (k == 500) g.position.x() = std::numeric_limits<double>::quiet_NaN();
      if (k >= 1000 && k < 1500) g.position.x() += 50.0, ++pushed_bad;  // a jump: gated, then isolated
      est.push(g);
    }
    est.step(SensorFeed::us(t));
  }
  const auto& g = est.estimate().gps;
  EXPECT_EQ(g.invalid, 1u);
  EXPECT_EQ(g.gated, 5u);
  EXPECT_EQ(g.isolated, 2u);  // the recovery's consistent fixes, tested while still isolated
  EXPECT_GE(g.failures, 1u);
  EXPECT_EQ(g.fused + g.gated + g.invalid + g.isolated, g.received);
  EXPECT_LT((est.estimate().position - feed.tr.position(20.0)).norm(), 1.0);  // the jump did not get in
  EXPECT_EQ(pushed_bad, 5);
}

// The float build of the mode: the same flight in single precision stays finite, positive definite
// and within a few of its sigmas of the truth (the double run's errors are a fraction of these).
TEST(EstimatorCoupled, TheFloatBuildNavigatesTheSameFlight) {
  SensorFeed feed(11, Vector3d::Zero());
  EstimatorConfig<float> c;
  c.filter = FilterMode::coupled;
  c.coupled.nav.flat_gravity = float(g0);
  c.coupled.nav.earth_rotation = false;
  c.coupled.initial_sigma_accel_bias = 0.01f;
  c.attitude.initial_sigma_attitude = 0.01f;
  c.translation.initial_sigma_position = 0.1f;
  c.translation.initial_sigma_velocity = 0.1f;
  Estimator<float> est(c);
  ASSERT_EQ(est.initialise(feed.tr.attitude(0).cast<float>(), feed.tr.position(0).cast<float>(),
                           feed.tr.velocity(0).cast<float>()),
            Status::ok);
  double worst = 0;
  for (int k = 1; k <= 4000; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<float>(k));
    if (k % 10 == 0) est.push(feed.compass<float>(t));
    if (k % 100 == 0) est.push(feed.gps<float>(t));
    const auto& e = est.step(SensorFeed::us(t));
    if (k % 100 != 0 || t < 10.0) continue;
    const Eigen::Matrix<double, 15, 15> P = est.coupled_filter().covariance().cast<double>();
    using Llt = Eigen::LLT<Eigen::Matrix<double, 15, 15>>;
    ASSERT_EQ(Llt(P).info(), Eigen::Success) << t;
    const double ea = feed.tr.attitude(t).angle_to(e.attitude.cast<double>());
    const double ep = (e.position.cast<double>() - feed.tr.position(t)).norm();
    worst = std::max({worst, ea / std::sqrt(P.block<3, 3>(0, 0).trace()), ep / std::sqrt(P.block<3, 3>(6, 6).trace())});
  }
  std::printf("  float: the largest error over its 3-axis sigma %.2f\n", worst);
  EXPECT_LT(worst, 4.0);
  EXPECT_EQ(est.estimate().covariance_repairs, 0u);
  EXPECT_EQ(est.estimate().mode, EstimatorMode::navigating);
}

// Started in flight (no initialise(): aligned from the sensors) by a pendulous tilt sensor, which
// reads the roll and pitch of the specific force, so in the turn of flight.hpp (2 m/s^2) the
// alignment and the attitude filter are off by about 11 deg; the compass reads the true yaw. GPS fixes
// with velocity at 1 Hz, 0.25 s late. The coupled filter's attitude error 12 s in, its 3-axis sigma,
// and how many starts took the tilt from GPS velocity (eqs. I22-I23).
struct InFlightStart {
  double error = 0, sigma = 0;  // rad
  std::uint32_t in_flight = 0;
  bool started = false;
};
InFlightStart start_in_flight(const EstimatorConfig<double>& cfg, const Flight& shape, int seed) {
  SensorFeed feed(300 + seed, Vector3d::Zero());
  feed.tr = shape;
  Estimator<double> est(cfg);
  std::deque<std::pair<int, GpsSample<double>>> pending;
  const int n = 1200;
  for (int k = 1; k <= n; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 0) {
      const Vector3d f = feed.tr.specific_force(t);  // what a pendulous sensor levels to
      const double roll = std::atan2(-f.y(), -f.z()), pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
      est.push(InclinometerSample<double>{SensorFeed::us(t), roll + feed.sigma_att * feed.rng.normal(),
                                          pitch + feed.sigma_att * feed.rng.normal()});
      est.push(feed.compass<double>(t));
    }
    if (k % 100 == 0) {
      GpsSample<double> g = feed.gps<double>(t);
      g.velocity = feed.tr.velocity(t) + 0.05 * feed.rng.normal3();
      g.velocity_sigma = 0.05;
      pending.push_back({k + 25, g});
    }
    while (!pending.empty() && pending.front().first <= k) est.push(pending.front().second), pending.pop_front();
    est.step(SensorFeed::us(t));
  }
  InFlightStart r;
  r.started = est.coupled_filter().initialised();
  r.in_flight = est.estimate().in_flight_alignments;
  if (!r.started) return r;
  r.error = feed.tr.attitude(n * feed.dt).angle_to(est.coupled_filter().state().q);
  r.sigma = std::sqrt(est.coupled_filter().covariance().block<3, 3>(0, 0).trace());
  return r;
}

TEST(EstimatorCoupled, AStartInATurnTakesItsTiltFromGpsVelocity) {
  const Flight turn;  // 20 m/s, 0.1 rad/s: 2 m/s^2
  for (int seed = 0; seed < 3; ++seed) {
    const InFlightStart on = start_in_flight(coupled(0.05), turn, seed);
    EstimatorConfig<double> cfg = coupled(0.05);
    cfg.coupled.align_in_flight = false;
    const InFlightStart off = start_in_flight(cfg, turn, seed);
    std::printf("  seed %d: aligned in flight %.3f deg (3-axis sigma %.3f deg); from the tilt sensor %.2f deg\n", seed,
                on.error / deg, on.sigma / deg, off.error / deg);
    ASSERT_TRUE(on.started && off.started);
    EXPECT_EQ(on.in_flight, 1u);
    EXPECT_EQ(off.in_flight, 0u);
    EXPECT_LT(on.error, 4 * on.sigma);
    EXPECT_LT(on.error, 1.0 * deg);
    EXPECT_GT(off.error, 5 * deg);  // what the alignment in flight is for
  }
}

// In a hover the tilt sensor reads gravity: the two tilts agree, and the attitude filter (the more
// precise) starts the coupled filter, as without velocity.
TEST(EstimatorCoupled, AStartInAHoverKeepsTheTiltSensorsTilt) {
  Flight hover;
  hover.V = 0, hover.Om = 0, hover.climb = 0, hover.roll_amp = 0, hover.pitch_amp = 0, hover.roll0 = 0.05;
  for (int seed = 0; seed < 3; ++seed) {
    const InFlightStart r = start_in_flight(coupled(0.05), hover, seed);
    ASSERT_TRUE(r.started);
    EXPECT_EQ(r.in_flight, 0u);
    EXPECT_LT(r.error, 4 * r.sigma);
  }
}

// A compass sample taken in a step before the coupled filter started (it arrives a few steps late)
// has nothing to be fused into at its time: counted stale, not invalid, and no flag latched.
TEST(EstimatorCoupled, ASampleFromBeforeTheStartIsStale) {
  Flight hover;
  hover.V = 0, hover.Om = 0, hover.climb = 0, hover.roll_amp = 0, hover.pitch_amp = 0;
  SensorFeed feed(41, Vector3d::Zero());
  feed.tr = hover;
  Estimator<double> est(coupled(0.05));
  bool sent = false;
  for (int k = 1; k <= 400; ++k) {
    const double t = k * feed.dt;
    est.push(feed.imu<double>(k));
    if (k % 10 == 5) est.push(feed.inclinometer<double>(t)), est.push(feed.compass<double>(t));  // the last 5 steps before a fix
    if (k % 100 == 0) {
      GpsSample<double> g = feed.gps<double>(t);
      g.velocity = feed.tr.velocity(t), g.velocity_sigma = 0.05;
      est.push(g);
    }
    const bool before = est.coupled_filter().initialised();
    est.step(SensorFeed::us(t));
    if (!before && est.coupled_filter().initialised() && !sent) {
      est.push(feed.compass<double>(t - 3 * feed.dt));  // three steps before the start, in order
      sent = true;
    }
  }
  ASSERT_TRUE(sent);
  const auto& c = est.estimate().compass;
  EXPECT_EQ(c.stale, 1u);
  EXPECT_EQ(c.invalid, 0u);
  EXPECT_EQ(est.estimate().flags_latched & flag_bad_input, 0u);
}

TEST(EstimatorCoupled, RefusedWhereItIsNotValid) {
  EstimatorConfig<double> c = coupled();
  c.coupled.sigma_accel_bias = -1;
  EXPECT_EQ(Estimator<double>(c).config_status(), Status::bad_noise);
  c = coupled();
  c.coupled.nav.latitude = 2.0;
  EXPECT_EQ(Estimator<double>(c).config_status(), Status::bad_noise);
  c = coupled();
  c.filter = FilterMode(7);
  EXPECT_EQ(Estimator<double>(c).config_status(), Status::bad_noise);
  c = coupled();
  c.coupled.alignment_span_us = 0;
  EXPECT_EQ(Estimator<double>(c).config_status(), Status::bad_noise);
}

}  // namespace
}  // namespace heliest::test

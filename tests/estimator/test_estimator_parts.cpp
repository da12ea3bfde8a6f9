// The Estimator's parts, each driven sample by sample without a flight: input queues, IMU check,
// step history, sensor health machine, timeouts, fault policy, alignment and the re-initialisation
// carry, integrity guard. Oracles are hand-derived values and closed-form kinematics.

#include <gtest/gtest.h>

#include <cmath>

#include "heliest/estimator/accounting.hpp"
#include "heliest/estimator/alignment.hpp"
#include "heliest/estimator/disturbance_hold.hpp"
#include "heliest/estimator/estimator.hpp"
#include "heliest/estimator/fault_policy.hpp"
#include "heliest/estimator/imu_check.hpp"
#include "heliest/estimator/input_queues.hpp"
#include "heliest/estimator/integrity_guard.hpp"
#include "heliest/estimator/sensor_health.hpp"
#include "heliest/estimator/step_history.hpp"
#include "heliest/estimator/vector_average.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

// ---- input queues ------------------------------------------------------------------------------

TEST(InputQueues, CountsEveryPushAndEveryRefusal) {
  InputQueues<double, 4, 2> q;
  int stored = 0;
  for (int k = 1; k <= 7; ++k) stored += q.push(ImuSample<double>{TimeUs(k * 10000)});
  for (int k = 1; k <= 3; ++k) stored += q.push(CompassSample<double>{TimeUs(k * 100000), 0.1 * k});
  EXPECT_EQ(stored, 4 + 2);
  EXPECT_EQ(q.received(Sensor::imu), 7u);
  EXPECT_EQ(q.dropped(Sensor::imu), 3u);
  EXPECT_EQ(q.received(Sensor::compass), 3u);
  EXPECT_EQ(q.dropped(Sensor::compass), 1u);
  EXPECT_EQ(q.received(Sensor::gps), 0u);
  // The stored ones come out first in, first out.
  ImuSample<double> s;
  for (int k = 1; k <= 4; ++k) {
    ASSERT_TRUE(q.imu().pop(s));
    EXPECT_EQ(s.time_us, TimeUs(k * 10000));
  }
  EXPECT_FALSE(q.imu().pop(s));
}

TEST(InputQueues, NextDueIsTheEarliestReachedWithTiesInSensorOrder) {
  InputQueues<double, 4, 4> q;
  EXPECT_EQ(q.next_due(1000000, true), Queue::none);
  q.push(GpsSample<double>{300});
  q.push(CompassSample<double>{300, 0.0});
  q.push(InclinometerSample<double>{500, 0.0, 0.0});
  EXPECT_EQ(q.next_due(299, false), Queue::none);  // nothing reached yet
  EXPECT_EQ(q.next_due(299, true), Queue::compass);  // aligning: everything is due; tie: compass before GPS
  EXPECT_EQ(q.next_due(300, false), Queue::compass);
  q.compass().pop();
  EXPECT_EQ(q.next_due(300, false), Queue::gps);
  q.gps().pop();
  EXPECT_EQ(q.next_due(400, false), Queue::none);
  EXPECT_EQ(q.next_due(500, false), Queue::inclinometer);
  q.push(CompassSample<double>{500, 0.0});
  EXPECT_EQ(q.next_due(500, false), Queue::inclinometer);  // tie: inclinometers first
}

// ---- IMU check -----------------------------------------------------------------------------------

TEST(ImuCheck, AnAxisAtItsRangeIsSaturatedJustBelowIsNot) {
  const double range = 100.0 * deg, acc = 10 * g0, dt = 0.01;
  ImuSample<double> s;
  s.delta_theta = Vector3<double>(0, -range * dt, 0);  // at the range: saturated
  EXPECT_EQ(check_imu(s, dt, range, acc), Status::rate_out_of_range);
  s.delta_theta.y() = -std::nextafter(range * dt, 0.0);
  EXPECT_EQ(check_imu(s, dt, range, acc), Status::ok);
  s.delta_velocity.z() = acc * dt;
  EXPECT_EQ(check_imu(s, dt, range, acc), Status::specific_force_out_of_range);
  // Rates (rad/s, m/s^2) are compared with the ranges themselves, not times dt.
  ImuSample<double> r;
  r.rates = true;
  r.delta_theta.x() = 0.9 * range;
  EXPECT_EQ(check_imu(r, dt, range, acc), Status::ok);
  r.dt = std::nan("");
  EXPECT_EQ(check_imu(r, dt, range, acc), Status::non_finite_input);
}

TEST(ImuCheck, IntervalsOnTimeLostFramesAndTooLong) {
  double missing = 0;
  EXPECT_EQ(classify_interval<double>(0, 10000, 0.01, 200000, missing), ImuInterval::on_time);
  EXPECT_NEAR(missing, 0.0, 1e-15);
  EXPECT_EQ(classify_interval<double>(0, 14000, 0.01, 200000, missing), ImuInterval::on_time);  // 4 ms: under half a step
  EXPECT_EQ(classify_interval<double>(0, 16000, 0.01, 200000, missing), ImuInterval::lost_frames);
  EXPECT_NEAR(missing, 0.006, 1e-15);
  EXPECT_EQ(classify_interval<double>(0, 200000, 0.01, 200000, missing), ImuInterval::lost_frames);  // at the limit
  EXPECT_EQ(classify_interval<double>(0, 200001, 0.01, 200000, missing), ImuInterval::too_long);
  EXPECT_TRUE(time_in_range((TimeUs(1) << 62) - 1));
  EXPECT_FALSE(time_in_range(TimeUs(1) << 62));
  EXPECT_FALSE(time_in_range(-(TimeUs(1) << 62)));
}

TEST(ImuInput, AdmitsInOrderAndBridgesLostFramesWithTheLastSample) {
  ImuInput<double> in;
  const double range = 100 * deg, acc = 10 * g0;
  ImuSample<double> a;
  a.time_us = 10000;
  a.delta_theta = Vector3<double>(1e-3, -2e-3, 4e-4);
  a.delta_velocity = Vector3<double>(0.01, 0, -0.098);
  auto v = in.admit(a, 10000, range, acc, 200000);
  ASSERT_EQ(v.status, Status::ok);
  EXPECT_EQ(v.dt, 0.01);  // dt 0: the nominal period
  EXPECT_EQ(v.interval, ImuInterval::on_time);  // the first sample has no interval before it
  in.accept(a, v.dt);
  ImuSample<double> late = a;
  late.time_us = 10000;
  EXPECT_EQ(in.admit(late, 10000, range, acc, 200000).status, Status::out_of_order);
  late.time_us = 60000;  // 40 ms lost before its 10 ms
  v = in.admit(late, 10000, range, acc, 200000);
  ASSERT_EQ(v.interval, ImuInterval::lost_frames);
  EXPECT_NEAR(v.missing, 0.04, 1e-15);
  const ImuSample<double> b = in.bridge(v.missing);  // increments over 40 ms: 4 x those over 10 ms
  EXPECT_LT((b.delta_theta - 4 * a.delta_theta).norm(), 1e-17);
  EXPECT_LT((b.delta_velocity - 4 * a.delta_velocity).norm(), 1e-15);
  ImuSample<double> r = a;
  r.rates = true;
  in.accept(r, 0.01);
  EXPECT_EQ(in.bridge(0.04).delta_theta, a.delta_theta);  // rates are held as they are
  EXPECT_EQ(in.last_us(), 10000);
}

// ---- step history --------------------------------------------------------------------------------

// Constant-acceleration motion, recorded every 10 ms: the oracle is the closed form.
struct Kinematics {
  Eigen::Vector3d r0{1, 2, 3}, u0{4, -5, 0.5}, a{0.3, 0.2, -0.1};
  Eigen::Vector3d r(double t) const { return r0 + u0 * t + a * (t * t / 2); }
  Eigen::Vector3d u(double t) const { return u0 + a * t; }
};

template <std::size_t N>
void record(StepHistory<double, N>& h, const Kinematics& k, int first, int last) {
  for (int i = first; i <= last; ++i) {
    const double t = i * 0.01;
    h.record({TimeUs(i) * 10000, 0.01, Quaternion<double>(), k.r(t), k.u(t), k.a, true});
  }
}

TEST(StepHistory, FindsTheStepThatContainsATime) {
  StepHistory<double, 4> h;
  EXPECT_EQ(h.at_or_after(0), -1);
  record(h, Kinematics(), 1, 4);  // steps at 10, 20, 30, 40 ms
  EXPECT_EQ(h.at_or_after(40000), 0);
  EXPECT_EQ(h.at_or_after(35000), 0);
  EXPECT_EQ(h.at_or_after(30000), 1);
  EXPECT_EQ(h.at_or_after(15000), 2);
  EXPECT_EQ(h.at_or_after(10000), 3);  // the oldest step, exactly at its time
  EXPECT_EQ(h.at_or_after(9999), -1);  // inside a step no longer recorded
  EXPECT_EQ(h.at_or_after(40001), -1); // not reached yet
  record(h, Kinematics(), 5, 5);       // 10 ms falls out
  EXPECT_EQ(h.size(), 4u);
  EXPECT_EQ(h.at_or_after(10000), -1);
  EXPECT_EQ(h.at_or_after(20000), 3);
}

TEST(StepHistory, NominalPositionAndTimeAtALateFixAreExactForConstantAcceleration) {
  const Kinematics k;
  StepHistory<double, 32> h;
  record(h, k, 1, 30);
  const TimeUs fix = 123456;  // inside the step ending at 130 ms
  const long j = h.at_or_after(fix);
  ASSERT_EQ(j, 30 - 13);
  EXPECT_NEAR(h.time_since(j, fix), 0.3 - 0.123456, 1e-15);
  EXPECT_LT((h.position_at(j, fix) - k.r(0.123456)).norm(), 1e-13);
  Eigen::Vector3d a;
  double span = 0;
  ASSERT_TRUE(h.mean_acceleration(a, span));
  EXPECT_NEAR(span, 0.29, 1e-15);
  EXPECT_LT((a - k.a).norm(), 1e-12);
}

TEST(StepHistory, ALateCorrectionIsCarriedAlongTheErrorDynamics) {
  // A correction (dr_fix, du) at the fix is, s seconds later, (dr_fix + du s, du): the error
  // dynamics of position and velocity. carry_correction() is given the newest step's (dr, du).
  StepHistory<double, 32> h;
  record(h, Kinematics(), 1, 30);
  const TimeUs fix = 205000;
  const long j = h.at_or_after(fix);
  const double tau = h.time_since(j, fix);
  const Eigen::Vector3d dr_fix(0.5, -0.2, 0.1), du(0.05, 0.02, -0.01);
  const Eigen::Vector3d dr_newest = dr_fix + du * tau;
  StepHistory<double, 32> before = h;
  h.carry_correction(j, tau, dr_newest, du);
  for (long i = 0; i < long(h.size()); ++i) {
    const auto& a = h.back(std::size_t(i));
    const auto& b = before.back(std::size_t(i));
    const double s = seconds(a.time_us - fix);
    if (i <= j) {
      EXPECT_LT((a.r - b.r - (dr_fix + du * s)).norm(), 1e-14) << i;
      EXPECT_LT((a.u - b.u - du).norm(), 1e-15) << i;
    } else {  // before the fix: untouched
      EXPECT_EQ(a.r, b.r);
      EXPECT_EQ(a.u, b.u);
    }
  }
}

// ---- sensor health --------------------------------------------------------------------------------

TEST(SensorHealthMachine, FailsAfterAGatedRunAndRecoversAfterAConsistentRun) {
  SensorHealthMachine m(SensorHealthConfig{3, 2, 0});
  using E = SensorHealthMachine::Event;
  // Two gated, one consistent: the run restarts.
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::ok), E::none);
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::non_finite_input), E::none);  // not a gate outcome: the run goes on
  EXPECT_FALSE(m.failed());
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::failed);
  EXPECT_TRUE(m.failed());
  EXPECT_EQ(m.failures(), 1u);
  // Failed: gated samples keep it failed, one consistent is not enough, two in a row restore it.
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::ok), E::none);
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::ok), E::none);
  EXPECT_TRUE(m.failed());
  EXPECT_EQ(m.judge(Status::ok), E::recovered);
  EXPECT_FALSE(m.failed());
  EXPECT_EQ(m.recoveries(), 1u);
  // And it takes a whole new run to fail again.
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::none);
  EXPECT_EQ(m.judge(Status::rejected_by_gate), E::failed);
  EXPECT_EQ(m.failures(), 2u);
}

TEST(SensorHealthMachine, NeverFailsWithoutALimit) {
  SensorHealthMachine m(SensorHealthConfig{0, 2, 0});
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(m.judge(Status::rejected_by_gate), SensorHealthMachine::Event::none);
  EXPECT_FALSE(m.failed());
}

TEST(SensorHealthMachine, StuckAfterRepeatsUntilTheValueChanges) {
  SensorHealthMachine m(SensorHealthConfig{5, 3, 3});
  EXPECT_FALSE(m.stuck(false));
  EXPECT_FALSE(m.stuck(true));
  EXPECT_FALSE(m.stuck(true));
  EXPECT_TRUE(m.stuck(true));  // the third repeat
  EXPECT_TRUE(m.is_stuck());
  EXPECT_TRUE(m.stuck(true));
  EXPECT_EQ(m.failures(), 1u);  // counted once per stuck episode
  EXPECT_FALSE(m.stuck(false));
  EXPECT_FALSE(m.is_stuck());
  EXPECT_EQ(m.recoveries(), 1u);
  SensorHealthMachine off(SensorHealthConfig{5, 3, 0});
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(off.stuck(true));
}

TEST(Timeouts, JudgedAgainstNow) {
  EXPECT_TRUE(timed_out(false, 0, 0, 50000));        // never a sample
  EXPECT_FALSE(timed_out(true, 100000, 150000, 50000));  // exactly the limit
  EXPECT_TRUE(timed_out(true, 100000, 150001, 50000));
  EXPECT_FALSE(timed_out(true, 100000, 90000, 50000));   // now behind the sample (clock skew)
}

// ---- fault policy ------------------------------------------------------------------------------------

TEST(FaultPolicy, SensorsFailingTogetherImplicateWhatTheyShare) {
  // (inclinometers, compass, GPS) failed -> what is re-opened; hand-derived from the rule.
  EXPECT_EQ(suspect(false, false, false), Suspect::none);
  EXPECT_EQ(suspect(true, false, false), Suspect::none);  // alone: the sensor is at fault
  EXPECT_EQ(suspect(false, true, false), Suspect::none);
  EXPECT_EQ(suspect(false, false, true), Suspect::none);
  EXPECT_EQ(suspect(true, true, false), Suspect::attitude);
  EXPECT_EQ(suspect(true, false, true), Suspect::attitude_and_translation);
  EXPECT_EQ(suspect(false, true, true), Suspect::attitude_and_translation);
  EXPECT_EQ(suspect(true, true, true), Suspect::attitude_and_translation);
}

TEST(FaultPolicy, ReopenedTranslationCoversTheLastInnovation) {
  const Vector6<double> d = Vector6<double>::Constant(0.01);
  const Vector3<double> z(3, 0.05, -2);
  Vector6<double> expected;
  expected << 9, 0.01, 4, 9.0 / 16, 0.01, 4.0 / 16;  // 4 s since the last fused fix
  EXPECT_LT((reopened_translation(d, z, 4.0) - expected).norm(), 1e-15);
  expected << 9, 0.01, 4, 9, 0.01, 4;  // under a second: tau = 1 s
  EXPECT_LT((reopened_translation(d, z, 0.2) - expected).norm(), 1e-15);
  EXPECT_LT((reopened_translation(d, z, -1.0) - expected).norm(), 1e-15);  // a fix newer than the IMU
}

// ---- alignment and the re-initialisation carry ----------------------------------------------------------

TEST(Alignment, NeedsBothSensorsAndStartsAtTheirAngles) {
  Alignment<double> a;
  a.compass(-2.5);
  EXPECT_FALSE(a.ready());
  a.inclinometers(0.2, -0.1);
  ASSERT_TRUE(a.ready());
  const Euler<double> e = euler_from_quaternion(a.attitude());  // round trip
  EXPECT_NEAR(e.phi, 0.2, 1e-14);
  EXPECT_NEAR(e.theta, -0.1, 1e-14);
  EXPECT_NEAR(e.psi, -2.5, 1e-14);
  a.reset();
  EXPECT_FALSE(a.ready());
}

TEST(VelocityCarry, StartVelocityAndVarianceGrowWithTheTimeCarried) {
  VelocityCarry<double> c;
  Vector6<double> d = Vector6<double>::Constant(0.01);
  EXPECT_EQ(c.release(5000000, d), Vector3<double>::Zero());  // nothing carried
  EXPECT_EQ(d, Vector6<double>::Constant(0.01));
  const Vector3<double> u(10, -2, 0.5), a(0.2, 0.1, 0);
  const double q = 0.05, T = 0.32;
  c.capture(1000000, u, true, a, T, q);
  ASSERT_TRUE(c.active());
  const Vector3<double> u0 = c.release(1750000, d);  // 0.75 s later
  EXPECT_LT((u0 - (u + a * 0.75)).norm(), 1e-14);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d(i), 0.01, 0);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(d(i), 0.01 + q * q * 0.75 + q * q / T * 0.75 * 0.75, 1e-15);
  EXPECT_FALSE(c.active());
}

// ---- integrity guard --------------------------------------------------------------------------------

TEST(IntegrityGuard, RepairsAnOverflowedCovarianceAndLeavesAHealthyFilterAlone) {
  AttitudeFilterConfig<double> cfg;
  AttitudeFilter<double> healthy(cfg);
  ASSERT_EQ(healthy.initialise(Quaternion<double>()), Status::ok);
  ASSERT_EQ(healthy.propagate(Vector3<double>(0.1, 0, 0), 0.01), Status::ok);
  EXPECT_EQ(guard_integrity(healthy), Integrity::fine);
  cfg.sigma_r = 1e200;  // absurd but finite: Q overflows
  AttitudeFilter<double> f(cfg);
  ASSERT_EQ(f.initialise(Quaternion<double>()), Status::ok);
  ASSERT_EQ(f.propagate(Vector3<double>(0.1, 0, 0), 0.01), Status::ok);
  ASSERT_FALSE(covariance_ok(f.covariance()));
  const Quaternion<double> q = f.quaternion();
  EXPECT_EQ(guard_integrity(f), Integrity::repaired);
  EXPECT_TRUE(covariance_ok(f.covariance()));
  EXPECT_EQ(f.quaternion().coeffs(), q.coeffs());
  TranslationFilter<double> t;
  EXPECT_EQ(guard_integrity(t), Integrity::fine);  // not initialised: nothing to check
}


// ---- accounting --------------------------------------------------------------------------------------

TEST(Accounting, EveryOutcomeInItsBucketAndLastSaysWhich) {
  SensorStatus st;
  UpdateResult<double, 1> r;
  r.nis = 2.5;
  r.status = Status::ok;
  count_update(st, r, false);
  EXPECT_EQ(st.fused, 1u);
  EXPECT_EQ(st.last, Status::ok);
  count_update(st, r, true);  // passed the gate while isolated: tested, not fused
  EXPECT_EQ(st.isolated, 1u);
  EXPECT_EQ(st.last, Status::isolated);
  r.status = Status::rejected_by_gate;
  r.nis = 40;
  count_update(st, r, true);
  EXPECT_EQ(st.gated, 1u);
  EXPECT_EQ(st.last, Status::rejected_by_gate);
  EXPECT_EQ(st.last_nis, 40.0f);
  EXPECT_EQ(st.nis_dof, 1);
  r.status = Status::singular_innovation;
  r.nis = 7;
  count_update(st, r, false);
  EXPECT_EQ(st.invalid, 1u);
  EXPECT_EQ(st.last_nis, 40.0f);  // no gate test: the NIS shown stays the last tested one
  EXPECT_EQ(st.fused + st.isolated + st.gated + st.invalid, 4u);
}

TEST(Accounting, FlagsOfASensorGoToTheirWords) {
  SensorStatus st;
  SensorHealthMachine h(SensorHealthConfig{1, 1, 0});
  h.judge(Status::rejected_by_gate);  // failed
  st.dropped = 1;
  std::uint32_t now = 0, latched = 0;
  publish_sensor(3, st, h, true, 1000000, 7000000, 5000000, now, latched);  // GPS, 6 s silent, limit 5 s
  EXPECT_TRUE(st.timed_out && st.failed);
  EXPECT_EQ(now, std::uint32_t(flag_gps_timeout | flag_gps_failed));
  EXPECT_EQ(latched, std::uint32_t(flag_samples_dropped));
  EXPECT_EQ(now & flags_latched_mask, 0u);
  EXPECT_EQ(latched & flags_now_mask, 0u);
  EXPECT_EQ(flags_now_mask & flags_latched_mask, 0u);
}

// ---- configs validated in every constructor; status codes that say what failed ---------------------------

TEST(ConfigValidation, EveryConstructorReportsAnUnusableConfig) {
  AttitudeFilterConfig<double> a;
  EXPECT_EQ(AttitudeFilter<double>(a).config_status(), Status::ok);
  a.sigma_r = -1;
  AttitudeFilter<double> bad_attitude(a);
  EXPECT_EQ(bad_attitude.config_status(), Status::bad_noise);
  EXPECT_EQ(bad_attitude.initialise(Quaternion<double>()), Status::bad_noise);
  EXPECT_FALSE(bad_attitude.initialised());
  a = AttitudeFilterConfig<double>();
  a.max_dt = a.min_dt / 2;
  EXPECT_EQ(AttitudeFilter<double>(a).config_status(), Status::bad_noise);
  TranslationFilterConfig<double> t;
  t.sigma_gps = std::nan("");
  EXPECT_EQ(TranslationFilter<double>(t).config_status(), Status::bad_noise);
  EstimatorConfig<double> e;
  EXPECT_EQ(Estimator<double>(e).config_status(), Status::ok);
  e.imu_period_us = 0;
  Estimator<double> bad(e);
  EXPECT_EQ(bad.config_status(), Status::bad_noise);
  EXPECT_EQ(bad.initialise(Quaternion<double>(), Vector3<double>::Zero()), Status::bad_noise);
  e = EstimatorConfig<double>();
  e.attitude.sigma_compass = 0;  // a filter's config, reported by the Estimator too
  EXPECT_EQ(Estimator<double>(e).config_status(), Status::bad_noise);
  e = EstimatorConfig<double>();
  e.attitude_nis_window = 65;
  EXPECT_EQ(Estimator<double>(e).config_status(), Status::bad_noise);
}

TEST(StatusCodes, AnIndefiniteInitialCovarianceIsBadCovarianceNotSingularInnovation) {
  Matrix6<double> P = Matrix6<double>::Identity();
  P(2, 2) = -1e-4;
  AttitudeFilter<double> a;
  EXPECT_EQ(a.initialise(Quaternion<double>(), Vector3<double>::Zero(), P), Status::bad_covariance);
  TranslationFilter<double> t;
  EXPECT_EQ(t.initialise(Vector3<double>::Zero(), Vector3<double>::Zero(), P), Status::bad_covariance);
  EXPECT_STREQ(to_string(Status::bad_covariance), "covariance not symmetric positive definite");
  EXPECT_STREQ(to_string(Status::isolated), "sensor isolated: tested, not fused");
}

// ---- raw inputs: queues, the IMU interval from time tags, the vector average -------------------

TEST(InputQueues, RawVectorsCountOnTheAngleSensorsSlotsAndAreOrderedWithThem) {
  InputQueues<double, 4, 2> q;
  q.push(AccelerometerSample<double>{200, Vector3<double>(0, 0, -9.8)});
  q.push(MagnetometerSample<double>{100, Vector3<double>(0.2, 0, 0.4)});
  q.push(CompassSample<double>{150, 0.0});
  EXPECT_EQ(q.received(Sensor::inclinometer), 1u);  // the accelerometer is the tilt sensor
  EXPECT_EQ(q.received(Sensor::compass), 2u);       // the magnetometer the heading sensor
  EXPECT_EQ(q.next_due(1000, false), Queue::magnetometer);
  q.magnetometer().pop();
  EXPECT_EQ(q.next_due(1000, false), Queue::compass);
  q.compass().pop();
  EXPECT_EQ(q.next_due(199, false), Queue::none);
  EXPECT_EQ(q.next_due(200, false), Queue::accelerometer);
  q.note_derived(Sensor::inclinometer);
  EXPECT_EQ(q.received(Sensor::inclinometer), 2u);
}

TEST(ImuInput, WithoutItsOwnDtASampleTakesTheTimeTagsInterval) {
  ImuInput<double> in;
  const double range = 100 * deg, acc = 10 * g0;
  ImuSample<double> s;
  s.rates = true;
  s.time_us = 1000000;
  auto v = in.admit(s, 4000, range, acc, 200000);
  EXPECT_EQ(v.dt, 0.004);  // the first: the configured period
  in.accept(s, v.dt, 4000, 200000);
  // Jitter: 4.4 ms and 3.6 ms are taken as they are, on time.
  s.time_us += 4400;
  v = in.admit(s, 4000, range, acc, 200000);
  EXPECT_NEAR(v.dt, 0.0044, 1e-15);
  EXPECT_EQ(v.interval, ImuInterval::on_time);
  in.accept(s, v.dt, 4000, 200000);
  EXPECT_NEAR(in.period(), 0.004 + (0.0044 - 0.004) / 8, 1e-15);  // the running mean moves by 1/8
  s.time_us += 3600;
  v = in.admit(s, 4000, range, acc, 200000);
  EXPECT_NEAR(v.dt, 0.0036, 1e-15);
  in.accept(s, v.dt, 4000, 200000);
  // 12.8 ms: beyond 1.5 periods, lost frames: the sample covers one (running) period.
  const double p = in.period();
  s.time_us += 12800;
  v = in.admit(s, 4000, range, acc, 200000);
  EXPECT_EQ(v.interval, ImuInterval::lost_frames);
  EXPECT_NEAR(v.dt, p, 1e-15);
  EXPECT_NEAR(v.missing, 0.0128 - p, 1e-12);
  in.accept(s, v.dt, 4000, 200000);
  // A sample with its own dt keeps it.
  s.dt = 0.0041;
  EXPECT_EQ(in.admit(s, 4000, range, acc, 200000).status, Status::out_of_order);
  s.time_us += 4100;
  EXPECT_EQ(in.admit(s, 4000, range, acc, 200000).dt, 0.0041);
}

TEST(VectorAverage, WindowsOfOnePeriodWithTheirWeightedMeanTime) {
  VectorAverage<double> avg;
  const TimeUs period = 100000;
  // 25 samples at 250 Hz in [0, 100 ms), the value k at sample k: the mean is 12, at 48 ms.
  for (int k = 0; k < 25; ++k)
    EXPECT_FALSE(avg.add(k * 4000, k * 4000, Vector3<double>::Constant(k), 1.0, period));
  EXPECT_EQ(avg.pending(), 25u);
  EXPECT_TRUE(avg.add(100000, 100000, Vector3<double>::Constant(100), 1.0, period));  // opens the next
  EXPECT_EQ(avg.done().samples, 25u);
  EXPECT_EQ(avg.done().time_us, 48000);
  EXPECT_NEAR(avg.done().mean.x(), 12.0, 1e-12);
  EXPECT_EQ(avg.pending(), 1u);
  // Weighted: an increment of weight 3 (its interval) counts three times a weight-1 sample.
  EXPECT_FALSE(avg.add(150000, 150000, Vector3<double>::Constant(3 * 4.0), 3.0, period));
  EXPECT_TRUE(avg.add(200000, 200000, Vector3<double>::Zero(), 1.0, period));
  // (100 + 12) / 4 = 28; time (100 ms + 3 x 150 ms) / 4 = 137.5 ms.
  EXPECT_NEAR(avg.done().mean.x(), 28.0, 1e-12);
  EXPECT_EQ(avg.done().time_us, 137500);
  // After a gap of more than a period the next window starts at the sample that ends it.
  EXPECT_TRUE(avg.add(750000, 750000, Vector3<double>::Zero(), 1.0, period));
  EXPECT_FALSE(avg.add(849000, 849000, Vector3<double>::Zero(), 1.0, period));
  EXPECT_TRUE(avg.add(850000, 850000, Vector3<double>::Zero(), 1.0, period));
  EXPECT_EQ(avg.done().samples, 2u);
}

// ---- disturbance hold ---------------------------------------------------------------------------

TEST(DisturbanceHold, APeakDecaysWithItsTimeConstantAndALargerSampleReplacesIt) {
  DisturbanceHold<double> hold;
  const TimeUs tau = 1000000;
  EXPECT_EQ(hold.observe(0, 0.2, tau), 0.2);
  EXPECT_EQ(hold.inflated(tau), 0.2);  // no interval yet: charged as it is
  // 10 ms later a clean sample: the peak is 0.2 / (1 + 0.01), charged sqrt(1 s / 10 ms) = 10 times.
  EXPECT_NEAR(hold.observe(10000, 0.0, tau), 0.2 / 1.01, 1e-15);
  EXPECT_NEAR(hold.inflated(tau), 10 * 0.2 / 1.01, 1e-14);
  // 2 s of clean samples at 100 Hz: 1.01^-201 of the peak, within 1.5 % of e^-2.01 (the
  // first-order decay's discretisation error, about dt / (2 tau) per time constant).
  for (int k = 2; k <= 201; ++k) hold.observe(k * 10000, 0.0, tau);
  EXPECT_NEAR(hold.held(), 0.2 * std::pow(1.01, -201), 1e-13);
  EXPECT_NEAR(hold.held() / (0.2 * std::exp(-2.01)), 1.0, 0.015);
  // A sample above the decayed peak replaces it; NaN leaves it.
  EXPECT_EQ(hold.observe(2020000, 0.3, tau), 0.3);
  EXPECT_NEAR(hold.observe(2030000, std::nan(""), tau), 0.3 / 1.01, 1e-15);
  // Time going backwards decays nothing; tau 0 holds nothing.
  EXPECT_NEAR(hold.observe(1000000, 0.0, tau), 0.3 / 1.01, 1e-15);
  EXPECT_EQ(hold.observe(2040000, 0.05, 0), 0.05);
  EXPECT_EQ(hold.observe(2050000, 0.0, 0), 0.0);
  EXPECT_EQ(hold.inflated(0), 0.0);
  // A disturbance within the sensor's own noise is not held.
  EXPECT_EQ(disturbance_beyond(0.01, 0.02), 0.0);
  EXPECT_NEAR(disturbance_beyond(0.05, 0.02), 0.03, 1e-17);
}

}  // namespace
}  // namespace heliest::test

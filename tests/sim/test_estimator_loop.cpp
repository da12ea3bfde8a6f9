// The library's Estimator in the simulator's loop. Oracles: the truth the simulator integrates (the
// estimator never sees it), the commands the controller is given, and the filters' own covariance
// (consistency: a consistent filter's normalised squared errors average about one).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "heliest_sim/csv.hpp"
#include "heliest_sim/estimator_observer.hpp"
#include "heliest_sim/scenario.hpp"

namespace heliest_sim {
namespace {

constexpr double kDeg = heliest::deg;
constexpr int kSeeds = 10;

struct LoopRun {
  RunSummary summary;
  Vec4 final_y = Vec4::Zero();        // theta, phi, psi, h at the end
  // Filter errors from t >= 1 s (after the alignment transient): sums of squares and of
  // squares normalised by the filter's own variance, per axis.
  Vec3 att_sq = Vec3::Zero(), pos_sq = Vec3::Zero(), vel_sq = Vec3::Zero();
  Vec3 att_nees = Vec3::Zero(), pos_nees = Vec3::Zero(), vel_nees = Vec3::Zero();
  long n = 0;
};

LoopRun run(FeedbackSource f, std::uint64_t seed, Alignment a = Alignment::kSensors) {
  const Model m;
  ScenarioConfig c;
  c.seed = seed;
  c.feedback = f;
  c.alignment = a;
  LoopRun out;
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) {
    out.final_y = Vec4(s.attitude.theta, s.attitude.phi, s.attitude.psi, -s.truth.p_n.z());
    if (s.t < 1.0 - 1e-9 || !s.estimate || !s.library) return;
    const heliest::Estimate<double>& e = *s.library;
    // Attitude error as the filter defines it: q_true = dq(delta-theta) (x) q_hat.
    const Vec3 dtheta = jpl_quaternion(s.truth.q_nb).small_angle_from(e.attitude);
    const Vec3 dp = e.position - s.truth.p_n, dv = e.velocity - s.v_n;
    out.att_sq += dtheta.cwiseAbs2();
    out.pos_sq += dp.cwiseAbs2();
    out.vel_sq += dv.cwiseAbs2();
    out.att_nees += dtheta.cwiseAbs2().cwiseQuotient(e.attitude_variance.head<3>());
    out.pos_nees += dp.cwiseAbs2().cwiseQuotient(e.translation_variance.head<3>());
    out.vel_nees += dv.cwiseAbs2().cwiseQuotient(e.translation_variance.tail<3>());
    ++out.n;
  });
  out.summary = r.run();
  return out;
}

void expect_tracks(const LoopRun& r, double attitude_bound, double height_bound) {
  const Vec4& e = r.summary.max_steady_error;
  EXPECT_LT(e(0), attitude_bound);
  EXPECT_LT(e(1), attitude_bound);
  EXPECT_LT(e(2), attitude_bound);
  EXPECT_LT(e(3), height_bound);
  // Against the commands themselves.
  EXPECT_NEAR(r.final_y(0), 20 * kDeg, attitude_bound);
  EXPECT_NEAR(r.final_y(1), -30 * kDeg, attitude_bound);
  EXPECT_NEAR(r.final_y(2), 0.0, attitude_bound);
  EXPECT_NEAR(r.final_y(3), 0.0, height_bound);
}

// Over kSeeds seeds with feedback f: every run tracks within the bounds; prints the worst errors.
void check_tracking(FeedbackSource f, double attitude_bound, double height_bound) {
  Vec4 worst = Vec4::Zero();
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const LoopRun r = run(f, seed);
    ASSERT_TRUE(r.summary.ok) << r.summary.message;
    worst = worst.cwiseMax(r.summary.max_steady_error);
    expect_tracks(r, attitude_bound, height_bound);
  }
  std::printf("%s feedback, %d seeds: worst steady errors theta %.3f phi %.3f psi %.3f deg, h %.3f m\n",
              to_string(f), kSeeds, worst(0) / kDeg, worst(1) / kDeg, worst(2) / kDeg, worst(3));
}

TEST(EstimatorLoop, EstimatorFeedbackTracksThePapersCommands) {
  check_tracking(FeedbackSource::kEstimator, 1.0 * kDeg, 1.0);
}

TEST(EstimatorLoop, DeadReckoningFeedbackTracksThePapersCommands) {
  // Dead reckoning keeps its alignment error (one inclinometer/compass sample, sigma 0.57 deg)
  // and drifts in height: looser bounds than the filter's.
  check_tracking(FeedbackSource::kDeadReckoning, 3.0 * kDeg, 5.0);
}

TEST(EstimatorLoop, FilterAccuracyAndConsistencyAgainstTheTruth) {
  Vec3 att = Vec3::Zero(), pos = Vec3::Zero(), vel = Vec3::Zero();
  Vec3 att_nees = Vec3::Zero(), pos_nees = Vec3::Zero(), vel_nees = Vec3::Zero();
  double dr_pos = 0, raw_att = 0, filt_att = 0;
  long n = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const LoopRun r = run(FeedbackSource::kEstimator, seed);
    ASSERT_TRUE(r.summary.ok) << r.summary.message;
    att += r.att_sq, pos += r.pos_sq, vel += r.vel_sq;
    att_nees += r.att_nees, pos_nees += r.pos_nees, vel_nees += r.vel_nees;
    n += r.n;
    const Accuracy& a = r.summary.accuracy;
    dr_pos += a.dead_reckoning.position.rms().norm();
    raw_att += a.raw.attitude.rms().norm();
    filt_att += a.filter.attitude.rms().norm();
  }
  att = (att / n).cwiseSqrt() / kDeg, pos = (pos / n).cwiseSqrt(), vel = (vel / n).cwiseSqrt();
  att_nees /= n, pos_nees /= n, vel_nees /= n;
  std::printf("filter RMS from 1 s, %d seeds: attitude %.3f %.3f %.3f deg, position %.3f %.3f %.3f m, "
              "velocity %.3f %.3f %.3f m/s\n", kSeeds, att.x(), att.y(), att.z(), pos.x(), pos.y(), pos.z(),
              vel.x(), vel.y(), vel.z());
  std::printf("normalised squared errors: attitude %.2f %.2f %.2f, position %.2f %.2f %.2f, velocity %.2f %.2f %.2f\n",
              att_nees.x(), att_nees.y(), att_nees.z(), pos_nees.x(), pos_nees.y(), pos_nees.z(), vel_nees.x(),
              vel_nees.y(), vel_nees.z());
  std::printf("whole-run RMS norms (mean over seeds): filter attitude %.3f deg, raw attitude %.3f deg, "
              "dead-reckoning position %.3f m\n", filt_att / kSeeds / kDeg, raw_att / kSeeds / kDeg, dr_pos / kSeeds);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(att(i), 0.35);
    EXPECT_LT(pos(i), 0.2);
    EXPECT_LT(vel(i), 0.15);
    // Consistency: the errors are about as large as the filter says. Time samples are strongly
    // correlated, so the band is wide (a 3x mis-scaled covariance still fails it).
    for (double v : {att_nees(i), pos_nees(i), vel_nees(i)}) {
      EXPECT_GT(v, 0.25);
      EXPECT_LT(v, 4.0);
    }
  }
  EXPECT_LT(filt_att, 0.5 * raw_att);  // the filter rejects most of the attitude sensors' noise
}

std::string run_csv(std::uint64_t seed) {
  const Model m;
  ScenarioConfig c;
  c.seed = seed;
  c.feedback = FeedbackSource::kEstimator;
  std::string out = timeseries_header();
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) { out += timeseries_row(s); });
  EXPECT_TRUE(r.run().ok);
  return out;
}

TEST(EstimatorLoop, ClosedLoopWithTheEstimatorIsDeterministic) {
  const std::string a = run_csv(7), b = run_csv(7), c = run_csv(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // The estimate columns are filled (the last row has every est_ and dr_ field).
  const std::string last = a.substr(a.rfind('\n', a.size() - 2) + 1);
  EXPECT_EQ(last.find(",,"), std::string::npos) << last;
}

}  // namespace
}  // namespace heliest_sim

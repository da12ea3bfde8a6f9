// The paper's verification (heliest-results --combinations): every helicopter with every controller
// and every feedback source; each run the run_one of its own configuration, reproducible; the NEES
// bounds the chi-square quantiles (a published table and a quadrature of the density written here);
// the goals judged as stated; the X-Cell 60 on the linear controller holding its commands. Short
// scenarios (a few simulated seconds, two seeds): about a second in the Release build.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "heliest_sim/monte_carlo.hpp"

using namespace heliest_sim;

namespace {

constexpr double kDeg = heliest::deg;

MonteCarloConfig small() {
  MonteCarloConfig c;  // every source, two seeds, a 3 s hover before the step
  c.seeds = 2;
  c.first_seed = 11;
  c.settle = 2.0;
  c.scenario.step_start = 3.0;
  c.scenario.duration = 7.5;
  c.scenario.alignment = Alignment::kTruth;
  return c;
}

// P(X <= x) for X ~ chi2(k): Simpson's rule on the density x^(k/2-1) e^(-x/2) / (2^(k/2) Gamma(k/2))
// (k >= 2, so the density is finite at 0), 20 000 panels.
double chi2_cdf_by_quadrature(double x, int k) {
  const double half = 0.5 * k, log_norm = -half * std::log(2.0) - std::lgamma(half);
  auto pdf = [&](double t) { return t <= 0 ? (k == 2 ? 0.5 : 0.0) : std::exp(log_norm + (half - 1) * std::log(t) - t / 2); };
  const int n = 20000;
  const double h = x / n;
  double s = pdf(0) + pdf(x);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * pdf(i * h);
  return s * h / 3.0;
}

const FeedbackSummary* summary(const MonteCarloResult& r, FeedbackSource f) {
  for (const FeedbackSummary& s : r.summaries)
    if (s.feedback == f) return &s;
  return nullptr;
}

void expect_same(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.ok, b.ok) << a.message << " / " << b.message;
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t i = 0; i < a.metrics.size(); ++i)
    EXPECT_EQ(a.metrics[i].value, b.metrics[i].value) << a.metrics[i].name;  // bit for bit
  ASSERT_EQ(a.consistency.size(), b.consistency.size());
  for (std::size_t i = 0; i < a.consistency.size(); ++i) {
    EXPECT_EQ(a.consistency[i].sum, b.consistency[i].sum) << a.consistency[i].name;
    EXPECT_EQ(a.consistency[i].count, b.consistency[i].count) << a.consistency[i].name;
  }
}

class Combinations : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { results_ = new std::vector<CombinationResult>(run_combinations(small(), verification_combinations())); }
  static void TearDownTestSuite() {
    delete results_;
    results_ = nullptr;
  }
  static const std::vector<CombinationResult>& results() { return *results_; }

 private:
  static std::vector<CombinationResult>* results_;
};
std::vector<CombinationResult>* Combinations::results_ = nullptr;

// Two helicopters by two controllers, each with the four feedback sources and both seeds run; the
// X-Cell at its own steps (10 / -10 deg), the A109 at the paper's (20 / -30 deg); the sensors (and
// so the estimator's settings, matched to them) the same for every combination.
TEST_F(Combinations, TableHasEveryCombinationAndSource) {
  std::set<std::pair<Helicopter, ControllerKind>> seen;
  ASSERT_EQ(results().size(), 4u);
  for (const CombinationResult& r : results()) {
    seen.insert({r.combination.helicopter, r.combination.controller});
    EXPECT_EQ(r.config.helicopter, r.combination.helicopter);
    EXPECT_EQ(r.config.scenario.controller, r.combination.controller);
    const bool xcell = r.combination.helicopter == Helicopter::kXCell60;
    EXPECT_DOUBLE_EQ(r.config.scenario.theta_cmd / kDeg, xcell ? 10.0 : 20.0);
    EXPECT_DOUBLE_EQ(r.config.scenario.phi_cmd / kDeg, xcell ? -10.0 : -30.0);
    const SensorConfig &a = r.config.scenario.sensors, &b = results().front().config.scenario.sensors;
    EXPECT_EQ(a.sigma_r, b.sigma_r);
    EXPECT_EQ(a.sigma_w, b.sigma_w);
    EXPECT_EQ(a.sigma_q, b.sigma_q);
    EXPECT_EQ(a.sigma_attitude, b.sigma_attitude);
    EXPECT_EQ(a.sigma_gps, b.sigma_gps);
    EXPECT_EQ(a.sigma_gps_velocity, b.sigma_gps_velocity);
    ASSERT_EQ(r.result.summaries.size(), 4u);
    for (FeedbackSource f : {FeedbackSource::kTruth, FeedbackSource::kSensors, FeedbackSource::kEstimator,
                             FeedbackSource::kDeadReckoning}) {
      const FeedbackSummary* s = summary(r.result, f);
      ASSERT_NE(s, nullptr) << to_string(f);
      EXPECT_EQ(s->runs, 2) << to_string(r.combination.helicopter) << " " << to_string(f);
      EXPECT_EQ(s->failed, 0);
    }
    EXPECT_TRUE(r.goals.judged);
  }
  EXPECT_EQ(seen.size(), 4u);
  // The JSON names every combination once, with its goals and its Monte Carlo.
  const std::string j = combinations_json(results());
  for (const char* cell : {"{\"helicopter\": \"a109\", \"controller\": \"io\"", "{\"helicopter\": \"a109\", \"controller\": \"lqr\"",
                           "{\"helicopter\": \"xcell60\", \"controller\": \"io\"",
                           "{\"helicopter\": \"xcell60\", \"controller\": \"lqr\""}) {
    const std::size_t at = j.find(cell);
    ASSERT_NE(at, std::string::npos) << cell;
    EXPECT_EQ(j.find(cell, at + 1), std::string::npos) << cell;
  }
  EXPECT_NE(j.find("\"helicopter\": \"xcell60\",\n    \"controller\": \"lqr\""), std::string::npos);  // in settings
}

// Each run of the table is run_one of its combination's configuration, bit for bit, and again the
// same when repeated; the helicopter is really the one flown (the same seed on the A109 differs).
TEST_F(Combinations, RunsAreReproducibleAndRunOneOfTheirConfiguration) {
  for (const CombinationResult& r : results()) {
    const RunResult& last = r.result.runs.back();  // feedback-major: dead reckoning, the second seed
    EXPECT_EQ(last.feedback, FeedbackSource::kDeadReckoning);
    EXPECT_EQ(last.seed, 12u);
    expect_same(last, run_one(r.config, FeedbackSource::kDeadReckoning, 12));
  }
  const CombinationResult& xl = results().back();
  ASSERT_EQ(xl.combination.helicopter, Helicopter::kXCell60);
  expect_same(run_one(xl.config, FeedbackSource::kEstimator, 11), run_one(xl.config, FeedbackSource::kEstimator, 11));
  MonteCarloConfig a109 = xl.config;
  a109.helicopter = Helicopter::kA109;
  const RunResult x = run_one(xl.config, FeedbackSource::kTruth, 11), a = run_one(a109, FeedbackSource::kTruth, 11);
  ASSERT_TRUE(x.ok && a.ok);
  EXPECT_NE(x.metrics.back().value, a.metrics.back().value);  // run.max_speed
}

// The 99.9 % (and 95 %) bounds of the averaged NEES over N runs are the chi2(dof N) quantiles over N:
// the 95 % ones against the published table (dof 6 x 2 runs = 12: 4.404 and 23.337), the 99.9 %
// ones by integrating the density here up to them (0.0005 and 0.9995).
TEST_F(Combinations, NeesBoundsAreChiSquareQuantiles) {
  int checked = 0;
  for (const CombinationResult& r : results()) {
    for (const ConsistencySummary& cs : summary(r.result, FeedbackSource::kEstimator)->consistency) {
      if (cs.name.rfind("nees.", 0) != 0) continue;
      ASSERT_EQ(cs.samples, 2) << cs.name;
      const int k = cs.dof * 2;
      EXPECT_NEAR(chi2_cdf_by_quadrature(2 * cs.lower999, k), 0.0005, 2e-6) << cs.name;
      EXPECT_NEAR(chi2_cdf_by_quadrature(2 * cs.upper999, k), 0.9995, 2e-6) << cs.name;
      if (cs.dof == 6) {
        EXPECT_NEAR(2 * cs.lower, 4.404, 1e-3) << cs.name;
        EXPECT_NEAR(2 * cs.upper, 23.337, 1e-3) << cs.name;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4 * 3);  // attitude 6, attitude 3, translation 6 for each combination
}

// The goals from hand-made summaries: the ratio is the estimator's tracking RMS over the truth's
// (theta 0.3 / 0.2 = 1.5, phi 0.5 / 0.2 = 2.5: missed), a NEES outside its 99.9 % bounds named.
TEST(CombinationGoals, RatioAndBoundsAsStated) {
  MonteCarloResult r;
  FeedbackSummary truth, est;
  truth.feedback = FeedbackSource::kTruth;
  est.feedback = FeedbackSource::kEstimator;
  truth.runs = est.runs = 50;
  truth.metrics = {{"tracking.theta.rms.deg", 0.2}, {"tracking.phi.rms.deg", 0.2}};
  est.metrics = {{"tracking.theta.rms.deg", 0.3}, {"tracking.phi.rms.deg", 0.5}};
  ConsistencySummary in{"nees.attitude6", 6, 6.1, 5.0, 7.0, 4.5, 7.6, 50};
  ConsistencySummary out{"nees.translation6", 6, 7.7, 5.0, 7.0, 4.5, 7.6, 50};
  ConsistencySummary nis{"nis.gps", 3, 100.0, 2.9, 3.1, 2.8, 3.2, 50};  // not a NEES: not judged
  est.consistency = {in, nis};
  r.summaries = {truth, est};
  CombinationGoals g = judge(r);
  ASSERT_TRUE(g.judged);
  EXPECT_DOUBLE_EQ(g.theta_ratio, 1.5);
  EXPECT_DOUBLE_EQ(g.phi_ratio, 2.5);
  EXPECT_FALSE(g.tracking_met);
  EXPECT_TRUE(g.nees_met);
  r.summaries[1].metrics[1].mean = 0.4;  // phi 2.0: on the limit, met
  r.summaries[1].consistency.push_back(out);
  g = judge(r);
  EXPECT_TRUE(g.tracking_met);
  EXPECT_FALSE(g.nees_met);
  ASSERT_EQ(g.nees_outside.size(), 1u);
  EXPECT_EQ(g.nees_outside[0].rfind("nees.translation6 7.7 outside", 0), 0u) << g.nees_outside[0];
  r.summaries[1].failed = 1;  // a failed run fails both
  g = judge(r);
  EXPECT_FALSE(g.tracking_met);
  r.summaries.pop_back();  // no estimator feedback: not judged
  EXPECT_FALSE(judge(r).judged);
}

// The X-Cell 60 on the linear controller with the truth fed back follows the verification's commands
// (theta 10, phi -10 deg, psi 0, h 0), the reference itself the oracle: theta and phi within 2.5 deg
// of it throughout (the step's transient), and away from the hover it was designed at, as it speeds
// up to 15 m/s, its integrators bring the errors down: at 12 s theta and phi within 0.2 deg, psi
// within 1 deg, h within 1 m, and theta, psi and h smaller than 4 s before.
TEST(CombinationGoals, XCell60OnTheLqrTracksItsReference) {
  const MonteCarloConfig base;  // named: GCC 12 at -O3 warns of a temporary's vector as maybe uninitialised
  const MonteCarloConfig c = for_combination(base, {Helicopter::kXCell60, ControllerKind::kLqr});
  ScenarioConfig s = c.scenario;
  s.duration = 12.0;
  const Model m = Model::of(c.helicopter);
  ScenarioRunner runner(m, s);
  double worst = 0;
  Vec4 at8 = Vec4::Zero(), at12 = Vec4::Zero();
  runner.on_record([&](const StepRecord& r) {
    const Vec4 e(r.reference.y(0) - r.attitude.theta, r.reference.y(1) - r.attitude.phi,
                 r.reference.y(2) - r.attitude.psi, r.reference.y(3) + r.truth.p_n.z());
    worst = std::max({worst, std::abs(e(0)), std::abs(e(1))});
    if (std::abs(r.t - 8.0) < 1e-9) at8 = e.cwiseAbs();
    if (std::abs(r.t - 12.0) < 1e-9) at12 = e.cwiseAbs();
  });
  const RunSummary r = runner.run();
  ASSERT_TRUE(r.ok) << r.message;
  std::printf("xcell60 lqr, truth: worst attitude error %.3g deg; at 8 s and 12 s: theta %.3g, %.3g, phi %.3g, %.3g, "
              "psi %.3g, %.3g deg, h %.3g, %.3g m\n", worst / kDeg, at8(0) / kDeg, at12(0) / kDeg, at8(1) / kDeg,
              at12(1) / kDeg, at8(2) / kDeg, at12(2) / kDeg, at8(3), at12(3));
  EXPECT_LT(worst, 2.5 * kDeg);
  EXPECT_LT(at12(0), 0.2 * kDeg);
  EXPECT_LT(at12(1), 0.2 * kDeg);
  EXPECT_LT(at12(2), 1.0 * kDeg);
  EXPECT_LT(at12(3), 1.0);
  for (int i : {0, 2, 3}) EXPECT_LT(at12(i), at8(i)) << i;
  EXPECT_GT(r.max_speed, 10.0);  // it flew off on the tilt
}

}  // namespace

// The Monte Carlo runner: its result is the same for any number of threads (each run depends only on
// its seed), every run equals the same seed run alone, and the summaries are the statistics of the
// runs (recomputed here from the per-run figures), with chi-square bounds from their definition.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "heliest/common/chi_square.hpp"
#include "heliest_sim/monte_carlo.hpp"

using namespace heliest_sim;

namespace {

MonteCarloConfig small() {
  MonteCarloConfig c;  // the 5 s scenario of ScenarioConfig's defaults, three seeds, two sources
  c.feedbacks = {FeedbackSource::kEstimator, FeedbackSource::kSensors};
  c.seeds = 3;
  c.first_seed = 7;
  c.settle = 2.0;
  return c;
}

// The JSON without the two lines that may differ between equal Monte Carlos (threads, wall time).
std::string without_run_details(const std::string& json) {
  return std::regex_replace(json, std::regex("\n  \"(threads|wall_s)\": [^\n]*"), "");
}

void expect_same(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.ok, b.ok);
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t i = 0; i < a.metrics.size(); ++i) {
    EXPECT_EQ(a.metrics[i].name, b.metrics[i].name);
    EXPECT_EQ(a.metrics[i].value, b.metrics[i].value) << a.metrics[i].name;  // bit for bit
  }
  ASSERT_EQ(a.consistency.size(), b.consistency.size());
  for (std::size_t i = 0; i < a.consistency.size(); ++i) {
    EXPECT_EQ(a.consistency[i].sum, b.consistency[i].sum) << a.consistency[i].name;
    EXPECT_EQ(a.consistency[i].count, b.consistency[i].count);
  }
}

TEST(MonteCarlo, SameResultForAnyThreadCountAndAlone) {
  MonteCarloConfig one = small(), three = small();
  one.threads = 1;
  three.threads = 3;
  const MonteCarloResult a = run_monte_carlo(one), b = run_monte_carlo(three);
  ASSERT_EQ(a.runs.size(), 6u);
  ASSERT_EQ(b.runs.size(), 6u);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    ASSERT_TRUE(a.runs[i].ok) << a.runs[i].message;
    expect_same(a.runs[i], b.runs[i]);
  }
  expect_same(a.runs[4], run_one(one, FeedbackSource::kSensors, 8));  // feedback-major, seeds in order
  // The whole document, settings and every summary, is the same (only threads and wall time differ).
  const std::string ja = to_json(one, a), jb = to_json(three, b);
  EXPECT_NE(ja, without_run_details(ja));  // the two lines were there and are gone
  EXPECT_EQ(without_run_details(ja), without_run_details(jb));
  EXPECT_NE(ja.find("\"filter.attitude.rms.phi\": {\"mean\": "), std::string::npos);  // results are in it
}

// The coupled mode is judged by its own filter: the NEES of the 15 states (and of the attitude, and
// of velocity with position) against the true state, inside the 99.9 % bounds over the seeds in a
// coordinated turn with GPS velocity; the same Monte Carlo with the accelerometers believed ten times
// better than they are must fall outside (teeth).
TEST(MonteCarlo, CoupledModeIsJudgedByItsOwnFilter) {
  MonteCarloConfig c;
  c.feedbacks = {FeedbackSource::kTruth};  // the same flight whatever the estimate
  c.seeds = 6;
  c.first_seed = 3;
  c.settle = 25.0;
  ScenarioConfig& s = c.scenario;
  s.alignment = Alignment::kTruth;
  s.filter = heliest::FilterMode::coupled;
  s.sensors.sigma_gps_velocity = 0.05;
  s.guidance.enabled = true;
  s.guidance.route = Route::kTurn;
  s.guidance.hover_leg = 10;
  s.guidance.cruise_speed = 15;
  s.guidance.acceleration = 1;
  s.guidance.max_tilt = 40 * heliest::deg;
  s.duration = 50;
  ASSERT_EQ(validate(s), "");
  const MonteCarloResult r = run_monte_carlo(c);
  ASSERT_EQ(r.summaries.size(), 1u);
  const FeedbackSummary& f = r.summaries.front();
  ASSERT_EQ(f.runs, 6) << (f.failures.empty() ? "" : f.failures.front());
  std::vector<std::string> names;
  for (const ConsistencySummary& cs : f.consistency) {
    names.push_back(cs.name);
    EXPECT_EQ(cs.samples, cs.name.rfind("nis.", 0) == 0 ? cs.samples : 6) << cs.name;
    std::printf("  %-24s dof %2d average %8.3f, 99.9 %% [%.3f, %.3f]\n", cs.name.c_str(), cs.dof, cs.average,
                cs.lower999, cs.upper999);
    EXPECT_TRUE(cs.inside999()) << cs.name << " " << cs.average;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"nees.coupled15", "nees.coupled_attitude3", "nees.coupled_nav6",
                                             "nis.compass", "nis.gps"}));
  EXPECT_EQ(f.consistency[4].dof, 6);  // position and velocity, one update

  heliest::EstimatorConfig<double> wrong = estimator_settings(s);
  wrong.translation.sigma_q /= 10;
  c.scenario.estimator = wrong;
  const MonteCarloResult w = run_monte_carlo(c);
  ASSERT_EQ(w.summaries.front().runs, 6);
  const ConsistencySummary& cw = w.summaries.front().consistency.front();
  std::printf("  accelerometers believed 10x better: %s %.3f (upper bound %.3f)\n", cw.name.c_str(), cw.average,
              cw.upper999);
  EXPECT_GT(cw.average, cw.upper999);
}

TEST(MonteCarlo, SummariesAreTheStatisticsOfTheRuns) {
  const MonteCarloConfig c = small();
  const MonteCarloResult r = run_monte_carlo(c);
  const FeedbackSummary& s = r.summaries.at(0);
  ASSERT_EQ(s.runs, 3);
  for (std::size_t i = 0; i < s.metrics.size(); ++i) {
    const double x0 = r.runs[0].metrics[i].value, x1 = r.runs[1].metrics[i].value, x2 = r.runs[2].metrics[i].value;
    const double mean = (x0 + x1 + x2) / 3;
    const double sd = std::sqrt(((x0 - mean) * (x0 - mean) + (x1 - mean) * (x1 - mean) + (x2 - mean) * (x2 - mean)) / 2);
    EXPECT_NEAR(s.metrics[i].mean, mean, 1e-12 * (1 + std::abs(mean))) << s.metrics[i].name;
    EXPECT_NEAR(s.metrics[i].sd, sd, 1e-9 * (1 + sd)) << s.metrics[i].name;
    EXPECT_EQ(s.metrics[i].max, std::max({x0, x1, x2}));
  }
  for (const ConsistencySummary& cs : s.consistency) {
    ASSERT_GT(cs.samples, 0) << cs.name;
    // The bounds are the 2.5 % and 97.5 % points of chi2(dof k) / k.
    const double k = static_cast<double>(cs.samples);
    EXPECT_NEAR(heliest::chi_square_cdf(cs.lower * k, cs.dof * k), 0.025, 1e-9) << cs.name;
    EXPECT_NEAR(heliest::chi_square_cdf(cs.upper * k, cs.dof * k), 0.975, 1e-9) << cs.name;
  }
  // Tracking and accuracy are there: the filters beat the held raw attitude even over 5 s.
  auto mean_of = [&](const std::string& n) {
    for (const MetricSummary& m : s.metrics)
      if (m.name == n) return m.mean;
    ADD_FAILURE() << n;
    return 0.0;
  };
  EXPECT_LT(mean_of("filter.attitude.rms.phi"), mean_of("raw.attitude.rms.phi"));
  EXPECT_GT(mean_of("tracking.theta.rms.deg"), 0.0);
}

// A NaN statistic must fail loudly, not pass for a zero error: null in the JSON (which the report
// generator refuses), nan in the runs CSV, and listed by non_finite() (heliest-results exits 1).
TEST(MonteCarlo, NonFiniteStatisticIsNullNotZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RunResult a, b;
  a.ok = b.ok = true;
  a.feedback = b.feedback = FeedbackSource::kEstimator;
  a.seed = 1, b.seed = 2;
  a.metrics = {{"filter.attitude.rms.phi", 0.5}, {"filter.attitude.rms.theta", nan}};
  b.metrics = {{"filter.attitude.rms.phi", 0.7}, {"filter.attitude.rms.theta", 0.2}};
  MonteCarloResult r;
  r.runs = {a, b};
  r.summaries = {summarise(FeedbackSource::kEstimator, {&r.runs[0], &r.runs[1]})};
  const std::string json = to_json(small(), r);
  EXPECT_NE(json.find("\"filter.attitude.rms.theta\": {\"mean\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"filter.attitude.rms.phi\": {\"mean\": 0.6,"), std::string::npos) << json;
  EXPECT_EQ(json.find("nan"), std::string::npos);  // not valid JSON
  const std::vector<std::string> bad = non_finite(r);
  ASSERT_FALSE(bad.empty());
  EXPECT_EQ(bad.front(), "estimator: filter.attitude.rms.theta mean");
  for (const std::string& x : bad) EXPECT_NE(x.find("rms.theta"), std::string::npos) << x;  // phi is fine
  EXPECT_NE(runs_csv(r).find(",nan"), std::string::npos);
  r.runs[0].metrics[1].value = 0.1;
  r.summaries = {summarise(FeedbackSource::kEstimator, {&r.runs[0], &r.runs[1]})};
  EXPECT_TRUE(non_finite(r).empty());
}

TEST(MonteCarlo, FailedRunsAreCountedNotAveraged) {
  MonteCarloConfig c = small();
  c.feedbacks = {FeedbackSource::kTruth};
  c.scenario.dt = 0.02;  // refused by validate(): too coarse for the model
  const MonteCarloResult r = run_monte_carlo(c);
  ASSERT_EQ(r.summaries.size(), 1u);
  EXPECT_EQ(r.summaries[0].failed, 3);
  EXPECT_EQ(r.summaries[0].runs, 0);
  EXPECT_EQ(r.summaries[0].failures.size(), 3u);
}

}  // namespace

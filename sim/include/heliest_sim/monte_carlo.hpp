// Monte Carlo of a scenario: many seeds for each feedback source, run in parallel, each run
// deterministic in its seed (results are identical for any thread count). Per run: RMS and maximum
// error of the filters, of dead reckoning and of the raw measurements; the controller's tracking
// error; the time-averaged NEES of each filter and NIS of each sensor. Over the seeds: mean, spread
// and the 95 % chi-square bounds of the averages.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "heliest_sim/scenario.hpp"

namespace heliest_sim {

struct MonteCarloConfig {
  ScenarioConfig scenario;  // seed and feedback are set per run
  Helicopter helicopter = Helicopter::kA109;  // the model flown (scenario.controller: its controller)
  std::vector<FeedbackSource> feedbacks = {FeedbackSource::kTruth, FeedbackSource::kSensors,
                                           FeedbackSource::kEstimator, FeedbackSource::kDeadReckoning};
  std::uint64_t first_seed = 1;
  int seeds = 50;
  // Errors and consistency are evaluated for t >= settle (s): after the alignment has settled and
  // the gyro bias has been learnt; tracking from the start of the manoeuvre (step start).
  double settle = 100.0;
  unsigned threads = 0;  // 0: one per core
};

// The paper's scenario as the Monte Carlo runs it: a 200 s hover (step start) before the paper's
// step to theta 20 deg, phi -30 deg (over 1.5 s), ending 4.5 s after the step starts, as the 5 s
// scenario does (the aircraft then flies back-left at about 20 m/s, near the end of collective);
// filters and dead reckoning start at the true state (a long ground alignment) with the gyro bias
// unknown to the filter (its 0.5 deg/s prior); errors and consistency from t = 100 s on (the bias
// learnt), and separately over the manoeuvre alone ("manoeuvre." metrics, from the step start). Every other setting is
// ScenarioConfig's default: the paper's noise figures, 100 Hz IMU, 10 Hz inclinometers and compass,
// 1 Hz GPS.
MonteCarloConfig paper_monte_carlo();

// One scalar of a run, named "<group>.<quantity>.<stat>.<axis>" (e.g. "filter.attitude.rms.phi");
// units: attitude and tracking deg, gyro bias deg/s, position m, velocity m/s; NEES/NIS unitless.
struct Metric {
  std::string name;
  double value = 0;
};

// The consistency sums of one statistic over one run: sum of the normalised squares and their count.
struct ChiSquareSum {
  std::string name;  // "nees.attitude6", "nis.gps", ...
  int dof = 0;
  double sum = 0;
  long count = 0;
  double average() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }
};

struct RunResult {
  FeedbackSource feedback = FeedbackSource::kTruth;
  std::uint64_t seed = 0;
  bool ok = false;
  std::string message;
  double wall = 0;  // s
  std::vector<Metric> metrics;          // the same names in the same order for every run
  std::vector<ChiSquareSum> consistency;  // likewise
};

// Runs one seed of the scenario with one feedback source.
RunResult run_one(const MonteCarloConfig& c, FeedbackSource f, std::uint64_t seed);

struct MetricSummary {
  std::string name;
  double mean = 0, sd = 0, min = 0, max = 0;  // over the seeds that ran
};

// ANEES / ANIS with their two-sided 95 % (and 99.9 %) chi-square bounds. NEES: the mean over the N seeds of each
// run's time average, bounds chi2(dof N)/N quantiles (time samples of one run are correlated, so only
// the runs count as independent). NIS: innovations are white for a consistent filter, so the pooled
// mean over all M updates, bounds from chi2(dof M)/M.
struct ConsistencySummary {
  std::string name;
  int dof = 0;
  double average = 0, lower = 0, upper = 0, lower999 = 0, upper999 = 0;
  long samples = 0;  // N runs (NEES) or M updates (NIS)
  bool inside() const { return average >= lower && average <= upper; }
  bool inside999() const { return average >= lower999 && average <= upper999; }
};

struct FeedbackSummary {
  FeedbackSource feedback = FeedbackSource::kTruth;
  int runs = 0, failed = 0;
  std::vector<std::string> failures;  // "seed N: message"
  std::vector<MetricSummary> metrics;
  std::vector<ConsistencySummary> consistency;
};

struct MonteCarloResult {
  std::vector<RunResult> runs;  // feedback-major, seeds in order
  std::vector<FeedbackSummary> summaries;
  double wall = 0;  // s, the whole Monte Carlo
  unsigned threads = 0;
};

// The paper's verification (issue 16): the Monte Carlo over every helicopter and controller, each
// with every feedback source, the same estimator settings and sensor noise figures for all.
struct Combination {
  Helicopter helicopter = Helicopter::kA109;
  ControllerKind controller = ControllerKind::kIoLinearising;
};
// The four combinations, A109 first, the paper's controller first.
std::vector<Combination> verification_combinations();
// The step commands the X-Cell 60 flies in place of the paper's 20 / -30 deg: 10 / -10 deg (theta,
// phi). At the paper's steps it is 10 m/s sideways after 2.8 s, where its tail rotor needs more than
// its 0.38 rad of pitch to hold the heading (docs/simulator.md); the A109 is four times its size.
constexpr double kXCell60ThetaCmd = 10.0 * heliest::deg, kXCell60PhiCmd = -10.0 * heliest::deg;
// base with the combination's helicopter and controller; the X-Cell's step commands as above. Every
// other setting, the sensors' and the estimator's included, is base's.
MonteCarloConfig for_combination(const MonteCarloConfig& base, const Combination& k);

// The verification's two goals for one combination, from its Monte Carlo (truth and estimator
// feedback must both have been run): tracking RMS with the estimator in the loop within
// kTrackingRatioGoal times the truth feedback's (theta and phi, means over the seeds), and every
// NEES of the estimator-feedback runs inside its 99.9 % chi-square bounds.
constexpr double kTrackingRatioGoal = 2.0;
struct CombinationGoals {
  bool judged = false;  // false: a source was not run or had no successful run
  double theta_ratio = 0, phi_ratio = 0;
  bool tracking_met = false;
  bool nees_met = false;
  std::vector<std::string> nees_outside;  // "nees.attitude6 7.1 outside [5.2, 6.9]"
};
CombinationGoals judge(const MonteCarloResult& r);

struct CombinationResult {
  Combination combination;
  MonteCarloConfig config;
  MonteCarloResult result;
  CombinationGoals goals;
};
// Runs for_combination(base, k) for each k in turn (each one's seeds in parallel, as
// run_monte_carlo).
std::vector<CombinationResult> run_combinations(const MonteCarloConfig& base, const std::vector<Combination>& ks,
                                                const std::function<void(int done, int total)>& progress = {});
// {"tool": "heliest-results --combinations", "combinations": [{"helicopter", "controller", "goals",
// "monte_carlo": to_json of its Monte Carlo}, ...]}
std::string combinations_json(const std::vector<CombinationResult>& r);

// progress(done, total) is called from the worker threads (serialised) after each run; may be empty.
MonteCarloResult run_monte_carlo(const MonteCarloConfig& c,
                                 const std::function<void(int done, int total)>& progress = {});

FeedbackSummary summarise(FeedbackSource f, const std::vector<const RunResult*>& runs);

// Machine-readable output: JSON of the settings, the seeds and every summary; CSV of every run.
std::string to_json(const MonteCarloConfig& c, const MonteCarloResult& r);
std::string runs_csv(const MonteCarloResult& r);
// "source: metric stat" of every summary statistic that is not finite (in the JSON: null). A NaN
// error means a run went wrong; heliest-results fails on any (the report would refuse them too).
std::vector<std::string> non_finite(const MonteCarloResult& r);

}  // namespace heliest_sim

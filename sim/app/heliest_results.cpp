// heliest-results: the Monte Carlo of the paper's scenario. Runs N seeds for each feedback source in
// parallel, prints the accuracy, tracking and consistency tables, and writes them as JSON (and every
// run as CSV) for the report generator (tools/make-report). --combinations: the same for every
// helicopter and controller (the paper's verification, tools/make-verification), with its goals.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "heliest_sim/cli.hpp"
#include "heliest_sim/monte_carlo.hpp"
#include "heliest_support/parse.hpp"
#include "io/cli.hpp"  // the one command-line parse step of the programs

using namespace heliest_sim;
using heliest_support::parse_finite;

namespace {

bool write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return f.good();
}

const MetricSummary* find(const FeedbackSummary& f, const std::string& name) {
  for (const MetricSummary& m : f.metrics)
    if (m.name == name) return &m;
  return nullptr;
}

void print_tables(const MonteCarloConfig& c, const MonteCarloResult& r) {
  std::printf("heliest-results: %d seeds (%llu..%llu) per feedback source, %u threads, %.1f s wall\n", c.seeds,
              static_cast<unsigned long long>(c.first_seed),
              static_cast<unsigned long long>(c.first_seed + static_cast<std::uint64_t>(c.seeds) - 1), r.threads,
              r.wall);
  const ScenarioConfig& s = c.scenario;
  if (s.guidance.enabled) {
    std::printf("scenario: %.1f s, guidance %s (bank %.0f deg, %.1f m/s, hover %.0f s)", s.duration,
                to_string(s.guidance.route),
                s.guidance.bank / heliest::deg, s.guidance.cruise_speed, s.guidance.hover_leg);
  } else {
    std::printf("scenario: %.1f s, step to theta %.0f, phi %.0f deg at %.1f s", s.duration,
                s.theta_cmd / heliest::deg, s.phi_cmd / heliest::deg, s.step_start);
  }
  std::printf("; %s filters aligned from %s; errors from t = %.1f s; mean (sd) over seeds\n",
              heliest::to_string(estimator_settings(s).filter), to_string(s.alignment), c.settle);
  const char* quantities[4][3] = {{"attitude", "deg", "phi,theta,psi"}, {"gyro_bias", "deg/s", "p,q,r"},
                                  {"position", "m", "north,east,down"}, {"velocity", "m/s", "vn,ve,vd"}};
  // The full accuracy table for the filters in the loop (the paper's setup), or the first source run.
  const FeedbackSummary* main = r.summaries.empty() ? nullptr : &r.summaries.front();
  for (const FeedbackSummary& f : r.summaries)
    if (f.feedback == FeedbackSource::kEstimator) main = &f;
  for (const FeedbackSummary& f : r.summaries) {
    std::printf("\nfeedback %s: %d runs ok, %d failed\n", to_string(f.feedback), f.runs, f.failed);
    for (const std::string& why : f.failures) std::printf("  failed: %s\n", why.c_str());
    if (f.runs == 0) continue;
    if (&f == main) {
      std::printf("  %-10s %-6s %-25s %-4s %17s %17s %17s\n", "quantity", "unit", "source", "stat", "x", "y", "z");
      for (const char* src : {"filter", "dead_reckoning", "raw", "manoeuvre.filter", "manoeuvre.dead_reckoning"}) {
        for (const auto& q : quantities) {
          for (const char* stat : {"rms", "max"}) {
            std::stringstream axes(q[2]);
            std::string axis, line;
            char buf[64];
            bool any = false;
            while (std::getline(axes, axis, ',')) {
              const MetricSummary* m = find(f, std::string(src) + "." + q[0] + "." + stat + "." + axis);
              any = any || m;
              std::snprintf(buf, sizeof buf, " %9.4f (%5.3g)", m ? m->mean : NAN, m ? m->sd : NAN);
              line += buf;
            }
            if (any) std::printf("  %-10s %-6s %-25s %-4s%s\n", q[0], q[1], src, stat, line.c_str());
          }
        }
      }
      std::printf("  (manoeuvre.*: from the step start to the end; raw: the held latest inclinometer, compass\n"
                  "   and GPS fix, velocity from the last two fixes; no bias estimate: its error is the true bias)\n");
    }
    const MetricSummary *tr = find(f, "tracking.theta.rms.deg"), *pr = find(f, "tracking.phi.rms.deg");
    const MetricSummary *tm = find(f, "tracking.theta.max.deg"), *pm = find(f, "tracking.phi.max.deg");
    std::printf("  tracking theta, phi (deg, from the step start): RMS %.4f (%.3g), %.4f (%.3g); max %.4f, %.4f\n",
                tr->mean, tr->sd, pr->mean, pr->sd, tm->mean, pm->mean);
    std::printf("  consistency (95%% and 99.9%% chi-square bounds):\n");
    for (const ConsistencySummary& cs : f.consistency) {
      std::printf("    %-22s dof %2d  average %8.3f  95%% [%6.3f, %6.3f] %-7s  99.9%% [%6.3f, %6.3f] %-7s (%ld %s)\n",
                  cs.name.c_str(), cs.dof, cs.average, cs.lower, cs.upper, cs.inside() ? "inside" : "OUTSIDE",
                  cs.lower999, cs.upper999, cs.inside999() ? "inside" : "OUTSIDE", cs.samples,
                  cs.name.rfind("nis.", 0) == 0 ? "updates" : "runs");
    }
  }
}

// False (with the non-finite statistics on stderr) when a statistic is not finite or a source had
// no successful run.
bool all_good(const MonteCarloResult& r) {
  const std::vector<std::string> bad_stats = non_finite(r);
  if (!bad_stats.empty()) {
    std::cerr << "heliest-results: " << bad_stats.size() << " statistics are not finite (null in the JSON):";
    for (const std::string& b : bad_stats) std::cerr << "\n  " << b;
    std::cerr << "\n";
    return false;
  }
  for (const FeedbackSummary& f : r.summaries)
    if (f.runs == 0) return false;
  return true;
}

void print_goals(const std::vector<CombinationResult>& rs) {
  std::printf("\ngoals per combination (estimator feedback): tracking RMS within %.0fx of truth feedback's, "
              "every NEES inside its 99.9%% bounds\n", kTrackingRatioGoal);
  for (const CombinationResult& r : rs) {
    const CombinationGoals& g = r.goals;
    std::printf("  %-8s %-4s tracking ratio theta %.3f, phi %.3f: %s; NEES: %s\n", to_string(r.combination.helicopter),
                to_string(r.combination.controller), g.theta_ratio, g.phi_ratio, g.tracking_met ? "met" : "MISSED",
                !g.judged ? "not judged (truth and estimator feedback must both run)" : g.nees_met ? "met" : "MISSED");
    for (const std::string& why : g.nees_outside) std::printf("    %s\n", why.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  MonteCarloConfig c = paper_monte_carlo();
  std::string json, csv;
  CliOptions scenario;
  scenario.scenario = c.scenario;
  CLI::App app("heliest-results: the Monte Carlo of the paper's scenario (tables on standard output). Takes\n"
               "every heliest-sim scenario option too; defaults: the paper's step after a 200 s hover\n"
               "(--step-start 200 --duration 204.5), --align truth.",
               "heliest-results");
  const char* mc = "Monte Carlo";
  std::uint64_t seeds = static_cast<std::uint64_t>(c.seeds), threads = c.threads;
  app.add_option("--seeds", seeds, "seeds per feedback source (default 50)")
      ->type_name("N")
      ->group(mc)
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{999999}));
  app.add_option("--first-seed", c.first_seed, "seeds N, N+1, ... (default 1)")->type_name("N")->group(mc);
  app.add_option_function<std::string>(
         "--sources",
         [&](const std::string& v) {
           c.feedbacks.clear();
           std::stringstream ss(v);
           std::string name;
           while (std::getline(ss, name, ',')) {
             FeedbackSource f;
             if (!parse_feedback(name, f))
               throw CLI::ValidationError("--sources: '" + name +
                                          "' is not one of truth, sensors, estimator, dead_reckoning");
             c.feedbacks.push_back(f);
           }
           if (c.feedbacks.empty()) throw CLI::ValidationError("--sources: no source given");
         },
         "comma-separated feedback sources (default truth,sensors,estimator,dead_reckoning)")
      ->type_name("LIST")
      ->group(mc);
  app.add_option_function<std::string>(
         "--settle",
         [&](const std::string& v) {
           if (!parse_finite(v, c.settle) || c.settle < 0)
             throw CLI::ValidationError("--settle: '" + v + "' is not a number >= 0");
         },
         "errors and NEES/NIS from t = S on (default 100)")
      ->type_name("S")
      ->group(mc);
  app.add_option("--threads", threads, "worker threads (default 0: one per core); results do not depend on it")
      ->type_name("N")
      ->group(mc)
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1023}));
  bool combinations = false;
  app.add_flag("--combinations", combinations,
               "the paper's verification: the Monte Carlo for each helicopter (a109, xcell60) and controller (io, lqr), "
               "the scenario options applying to all, except the X-Cell's step commands (10 / -10 deg); its goals "
               "judged; --json writes every combination")
      ->group(mc);
  app.add_option("--json", json, "summaries, settings and seeds as JSON")->type_name("FILE")->group(mc);
  app.add_option("--runs-csv", csv, "every run's figures as CSV")->type_name("FILE")->group(mc);
  add_scenario_options(app, scenario, /*scenario_only=*/true);
  if (const auto exit_status = heliest::io::parse_command_line(app, argc, argv)) return *exit_status;
  c.seeds = static_cast<int>(seeds);
  c.threads = static_cast<unsigned>(threads);
  c.scenario = scenario.scenario;
  const std::string bad = validate(c.scenario);
  if (!bad.empty()) {
    std::cerr << "heliest-results: impossible scenario: " << bad << "\n";
    return 2;
  }
  if (c.settle >= c.scenario.duration) {
    std::cerr << "heliest-results: --settle " << c.settle << " s is not before the end of the run ("
              << c.scenario.duration << " s)\n";
    return 2;
  }
  if (combinations && !csv.empty()) {
    std::cerr << "heliest-results: --runs-csv is for one Monte Carlo, not with --combinations\n";
    return 2;
  }
  // A progress bar only for a person watching: stderr a terminal.
  const bool tty = isatty(STDERR_FILENO);
  auto progress = [&](int done, int total) {
    const int width = 40, fill = done * width / total;
    std::fprintf(stderr, "\r[%s%s] %d/%d runs", std::string(fill, '#').c_str(), std::string(width - fill, '.').c_str(),
                 done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
  if (combinations) {
    const std::vector<CombinationResult> rs =
        run_combinations(c, verification_combinations(), tty ? progress : std::function<void(int, int)>{});
    bool ok = true;
    for (const CombinationResult& r : rs) {
      std::printf("\n=== helicopter %s, controller %s ===\n", to_string(r.combination.helicopter),
                  to_string(r.combination.controller));
      print_tables(r.config, r.result);
      ok = all_good(r.result) && ok;
    }
    print_goals(rs);
    if (!json.empty() && !write_text(json, combinations_json(rs))) {
      std::cerr << "heliest-results: cannot write '" << json << "'\n";
      return 1;
    }
    return ok ? 0 : 1;
  }
  const MonteCarloResult r = tty ? run_monte_carlo(c, progress) : run_monte_carlo(c);
  print_tables(c, r);
  if (!json.empty() && !write_text(json, to_json(c, r))) {
    std::cerr << "heliest-results: cannot write '" << json << "'\n";
    return 1;
  }
  if (!csv.empty() && !write_text(csv, runs_csv(r))) {
    std::cerr << "heliest-results: cannot write '" << csv << "'\n";
    return 1;
  }
  return all_good(r) ? 0 : 1;
}

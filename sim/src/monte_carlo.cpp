#include "heliest_sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include <Eigen/Cholesky>

#include "heliest/common/chi_square.hpp"
#include "heliest_sim/accuracy.hpp"
#include "heliest_sim/estimator_observer.hpp"

namespace heliest_sim {
namespace {

const char* const kAxes[4][3] = {{"phi", "theta", "psi"}, {"p", "q", "r"}, {"north", "east", "down"}, {"vn", "ve", "vd"}};
const char* const kQuantities[4] = {"attitude", "gyro_bias", "position", "velocity"};

void add_errors(const char* group, const SourceErrors& s, std::vector<Metric>& out) {
  const ErrorStats<3>* stats[4] = {&s.attitude, &s.gyro_bias, &s.position, &s.velocity};
  for (int q = 0; q < 4; ++q) {
    const double scale = q < 2 ? 1.0 / heliest::deg : 1.0;  // angles in deg, rates in deg/s
    const Vec3 rms = stats[q]->rms() * scale, mx = stats[q]->max_abs * scale;
    for (int a = 0; a < 3; ++a) out.push_back({std::string(group) + "." + kQuantities[q] + ".rms." + kAxes[q][a], rms(a)});
    for (int a = 0; a < 3; ++a) out.push_back({std::string(group) + "." + kQuantities[q] + ".max." + kAxes[q][a], mx(a)});
  }
}

// Counts one normalised square of x under covariance P into s.
template <int N>
void add_nees(const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& P, ChiSquareSum& s) {
  const Eigen::LDLT<Eigen::Matrix<double, N, N>> ldlt(P);
  if (ldlt.info() != Eigen::Success) return;
  s.sum += x.dot(ldlt.solve(x));
  ++s.count;
}

double sample_sd(const std::vector<double>& v, double mean) {
  if (v.size() < 2) return 0.0;
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// A number as text: JSON has no NaN or infinity, so there a non-finite value is null (which the
// report generator refuses: a NaN must not pass for a small error); the CSV keeps nan / inf.
void put_number(std::string& s, double v, bool json = true) {
  if (json && !std::isfinite(v)) {
    s += "null";
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  s += buf;
}

std::string quoted(const std::string& t) { return "\"" + t + "\""; }

}  // namespace

MonteCarloConfig paper_monte_carlo() {
  MonteCarloConfig c;
  c.scenario.step_start = 200.0;
  c.scenario.duration = c.scenario.step_start + 4.5;
  c.scenario.alignment = Alignment::kTruth;
  c.settle = 100.0;
  return c;
}

RunResult run_one(const MonteCarloConfig& c, FeedbackSource f, std::uint64_t seed) {
  RunResult out;
  out.feedback = f;
  out.seed = seed;
  ScenarioConfig sc = c.scenario;
  sc.seed = seed;
  sc.feedback = f;
  const Model model = Model::of(c.helicopter);
  EstimatorObserver est(estimator_settings(sc), sc.alignment);
  const bool coupled = est.estimator().config().filter == heliest::FilterMode::coupled;
  DeadReckoningObserver dr(est);
  ScenarioRunner runner(model, sc);
  runner.set_observer(FeedbackSource::kEstimator, &est);
  runner.set_observer(FeedbackSource::kDeadReckoning, &dr);

  SourceErrors filter, dead, raw;
  SourceErrors m_filter, m_dead, m_raw;  // the manoeuvre alone: from the step start
  ErrorStats<2> tracking;
  ChiSquareSum nees6{"nees.attitude6", 6}, nees3{"nees.attitude3", 3}, nees_t{"nees.translation6", 6};
  // The coupled mode's filter: all 15 states, attitude alone, velocity and position.
  ChiSquareSum nees15{"nees.coupled15", 15}, nees_ca{"nees.coupled_attitude3", 3}, nees_cn{"nees.coupled_nav6", 6};
  ChiSquareSum nis_incl{"nis.inclinometer", 2}, nis_compass{"nis.compass", 1};
  // A fix with velocity is one 6-row update, in either mode.
  ChiSquareSum nis_gps{"nis.gps", sc.sensors.sigma_gps_velocity > 0 ? 6 : 3};
  std::uint32_t seen[3] = {0, 0, 0};
  const double track_from = sc.guidance.enabled ? c.settle : sc.step_start;
  const Vec3 zero = Vec3::Zero();
  runner.on_record([&](const StepRecord& r) {
    const bool settled = r.t >= c.settle - 1e-9;
    if (r.t >= track_from - 1e-9) {
      tracking.add(Eigen::Vector2d(r.reference.y(0) - r.attitude.theta, r.reference.y(1) - r.attitude.phi));
    }
    const heliest::Estimate<double>* e = r.estimate ? r.library : nullptr;
    if (e) {
      // Each new innovation (fused or gated) of each aiding sensor, once the filters run.
      auto nis = [&](const heliest::SensorStatus& s, std::uint32_t& n_seen, ChiSquareSum& sum) {
        const std::uint32_t n = s.fused + s.gated;
        if (n == n_seen) return;
        n_seen = n;
        if (settled && s.nis_dof > 0) sum.sum += s.last_nis, ++sum.count;
      };
      nis(e->inclinometer, seen[0], nis_incl);
      nis(e->compass, seen[1], nis_compass);
      nis(e->gps, seen[2], nis_gps);
    }
    const TruthSample truth{r.attitude, r.truth.p_n, r.v_n, r.gyro_bias};
    if (!sc.guidance.enabled && r.t >= sc.step_start - 1e-9) {
      if (r.estimate && e) m_filter.add(*r.estimate, &e->gyro_bias, truth);
      if (r.dead_reckoning) m_dead.add(*r.dead_reckoning, &zero, truth);
      if (r.raw) m_raw.add(*r.raw, &zero, truth);
    }
    if (!settled) return;
    if (r.estimate && e) filter.add(*r.estimate, &e->gyro_bias, truth);
    if (r.dead_reckoning) dead.add(*r.dead_reckoning, &zero, truth);
    if (r.raw) raw.add(*r.raw, &zero, truth);
    if (e && coupled) {
      // The coupled filter's error state (docs/ins.md, section 1): true = estimate (+) error. The
      // simulated accelerometers have no bias.
      const heliest::InsFilter<double>& ins = est.estimator().coupled_filter();
      if (!ins.initialised()) return;
      const auto& x = ins.state();
      Eigen::Matrix<double, 15, 1> d;
      d << jpl_quaternion(r.truth.q_nb).small_angle_from(x.q), r.v_n - x.v, r.truth.p_n - x.p, r.gyro_bias - x.gyro_bias,
          -x.accel_bias;
      const Eigen::Matrix<double, 15, 15>& P = ins.covariance();
      add_nees<15>(d, P, nees15);
      add_nees<3>(d.head<3>(), P.topLeftCorner<3, 3>(), nees_ca);
      add_nees<6>(d.segment<6>(3), P.block<6, 6>(3, 3), nees_cn);
    } else if (e) {
      // Error states as the filters define them: q = dq(delta-theta) (x) q_hat, b = b_hat + delta-b;
      // delta-r = r_m - r_t, delta-u = u_m - u_t (eqs. 1-2).
      const auto& P_a = est.estimator().attitude_filter().covariance();
      const auto& P_t = est.estimator().translation_filter().covariance();
      Eigen::Matrix<double, 6, 1> da, dt;
      da.head<3>() = jpl_quaternion(r.truth.q_nb).small_angle_from(e->attitude);
      da.tail<3>() = r.gyro_bias - e->gyro_bias;
      dt.head<3>() = e->position - r.truth.p_n;
      dt.tail<3>() = e->velocity - r.v_n;
      add_nees<6>(da, P_a, nees6);
      add_nees<3>(da.head<3>(), P_a.topLeftCorner<3, 3>(), nees3);
      add_nees<6>(dt, P_t, nees_t);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  const RunSummary s = runner.run();
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.ok = s.ok;
  out.message = s.message;
  if (!s.ok) return out;
  add_errors("filter", filter, out.metrics);
  add_errors("dead_reckoning", dead, out.metrics);
  add_errors("raw", raw, out.metrics);
  add_errors("manoeuvre.filter", m_filter, out.metrics);
  add_errors("manoeuvre.dead_reckoning", m_dead, out.metrics);
  add_errors("manoeuvre.raw", m_raw, out.metrics);
  const Eigen::Vector2d trms = tracking.rms() / heliest::deg, tmax = tracking.max_abs / heliest::deg;
  out.metrics.push_back({"tracking.theta.rms.deg", trms(0)});
  out.metrics.push_back({"tracking.phi.rms.deg", trms(1)});
  out.metrics.push_back({"tracking.theta.max.deg", tmax(0)});
  out.metrics.push_back({"tracking.phi.max.deg", tmax(1)});
  out.metrics.push_back({"run.max_speed.max.mps", s.max_speed});
  if (coupled) {
    // The tilt sensor is fused only as the mode's optional aid.
    out.consistency = {nees15, nees_ca, nees_cn, nis_compass, nis_gps};
    if (est.estimator().config().coupled.tilt_aid) out.consistency.push_back(nis_incl);
  } else {
    out.consistency = {nees6, nees3, nees_t, nis_incl, nis_compass, nis_gps};
  }
  return out;
}

FeedbackSummary summarise(FeedbackSource f, const std::vector<const RunResult*>& runs) {
  FeedbackSummary fs;
  fs.feedback = f;
  std::vector<const RunResult*> ok;
  for (const RunResult* r : runs) {
    if (r->ok) ok.push_back(r);
    else fs.failures.push_back("seed " + std::to_string(r->seed) + ": " + r->message);
  }
  fs.runs = static_cast<int>(ok.size());
  fs.failed = static_cast<int>(runs.size() - ok.size());
  if (ok.empty()) return fs;
  std::vector<double> v;
  for (std::size_t i = 0; i < ok.front()->metrics.size(); ++i) {
    v.clear();
    for (const RunResult* r : ok) v.push_back(r->metrics[i].value);
    MetricSummary m;
    m.name = ok.front()->metrics[i].name;
    double sum = 0;
    for (double x : v) sum += x;
    m.mean = sum / static_cast<double>(v.size());
    m.sd = sample_sd(v, m.mean);
    m.min = *std::min_element(v.begin(), v.end());
    m.max = *std::max_element(v.begin(), v.end());
    fs.metrics.push_back(m);
  }
  for (std::size_t i = 0; i < ok.front()->consistency.size(); ++i) {
    const ChiSquareSum& first = ok.front()->consistency[i];
    ConsistencySummary cs;
    cs.name = first.name;
    cs.dof = first.dof;
    const bool pooled = first.name.rfind("nis.", 0) == 0;
    double sum = 0;
    long n = 0;
    for (const RunResult* r : ok) {
      const ChiSquareSum& x = r->consistency[i];
      if (x.count == 0) continue;
      if (pooled) sum += x.sum, n += x.count;
      else sum += x.average(), ++n;
    }
    cs.samples = n;
    if (n > 0) {
      const double k = static_cast<double>(n);
      cs.average = sum / k;
      cs.lower = heliest::chi_square_quantile(0.025, cs.dof * k) / k;
      cs.upper = heliest::chi_square_quantile(0.975, cs.dof * k) / k;
      cs.lower999 = heliest::chi_square_quantile(0.0005, cs.dof * k) / k;
      cs.upper999 = heliest::chi_square_quantile(0.9995, cs.dof * k) / k;
    }
    fs.consistency.push_back(cs);
  }
  return fs;
}

MonteCarloResult run_monte_carlo(const MonteCarloConfig& c, const std::function<void(int, int)>& progress) {
  MonteCarloResult res;
  struct Job {
    FeedbackSource f;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  for (FeedbackSource f : c.feedbacks)
    for (int i = 0; i < c.seeds; ++i) jobs.push_back({f, c.first_seed + static_cast<std::uint64_t>(i)});
  res.runs.resize(jobs.size());
  unsigned n_threads = c.threads ? c.threads : std::max(1u, std::thread::hardware_concurrency());
  n_threads = static_cast<unsigned>(std::min<std::size_t>(n_threads, std::max<std::size_t>(1, jobs.size())));
  res.threads = n_threads;
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  int done = 0;
  const int total = static_cast<int>(jobs.size());
  // Each run writes only its own slot: the result does not depend on which thread ran it, or when.
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      res.runs[i] = run_one(c, jobs[i].f, jobs[i].seed);
      const std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) progress(done, total);
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  res.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (FeedbackSource f : c.feedbacks) {
    std::vector<const RunResult*> mine;
    for (const RunResult& r : res.runs)
      if (r.feedback == f) mine.push_back(&r);
    res.summaries.push_back(summarise(f, mine));
  }
  return res;
}

std::string to_json(const MonteCarloConfig& c, const MonteCarloResult& r) {
  const ScenarioConfig& s = c.scenario;
  const SensorConfig& n = s.sensors;
  const double deg = heliest::deg;
  std::string j = "{\n  \"tool\": \"heliest-results\",\n  \"settings\": {\n";
  const std::pair<const char*, double> settings[] = {
      {"duration_s", s.duration}, {"dt_s", s.dt}, {"control_rate_hz", s.control_rate}, {"log_rate_hz", s.log_rate},
      {"theta_cmd_deg", s.theta_cmd / deg}, {"phi_cmd_deg", s.phi_cmd / deg}, {"psi_cmd_deg", s.psi_cmd / deg},
      {"h_cmd_m", s.h_cmd}, {"step_start_s", s.step_start}, {"step_duration_s", s.step_duration},
      {"settle_s", c.settle}, {"imu_rate_hz", n.imu_rate}, {"inclinometer_rate_hz", n.inclinometer_rate},
      {"compass_rate_hz", n.compass_rate}, {"gps_rate_hz", n.gps_rate}, {"gps_latency_s", n.gps_latency},
      {"sigma_r_deg_s_rthz", n.sigma_r / deg}, {"sigma_w_deg_s_rts", n.sigma_w / deg},
      {"gyro_bias_x_deg_s", n.gyro_initial_bias.x() / deg}, {"gyro_bias_y_deg_s", n.gyro_initial_bias.y() / deg},
      {"gyro_bias_z_deg_s", n.gyro_initial_bias.z() / deg}, {"sigma_q_m_s_rts", n.sigma_q},
      {"sigma_attitude_rad", n.sigma_attitude}, {"sigma_gps_m", n.sigma_gps},
      {"sigma_gps_velocity_m_s", n.sigma_gps_velocity}, {"guidance", s.guidance.enabled ? 1.0 : 0.0},
      {"bank_deg", s.guidance.bank / deg}, {"cruise_speed_m_s", s.guidance.cruise_speed},
      {"acceleration_m_s2", s.guidance.acceleration}, {"hover_leg_s", s.guidance.hover_leg}};
  for (const auto& [k, v] : settings) {
    j += "    " + quoted(k) + ": ";
    put_number(j, v);
    j += ",\n";
  }
  j += "    \"helicopter\": " + quoted(to_string(c.helicopter)) + ",\n";
  j += "    \"controller\": " + quoted(to_string(s.controller)) + ",\n";
  j += "    \"alignment\": " + quoted(to_string(s.alignment)) + ",\n";
  j += "    \"filter\": " + quoted(heliest::to_string(s.estimator ? s.estimator->filter : s.filter)) + ",\n";
  j += std::string("    \"route\": ") + quoted(s.guidance.enabled ? to_string(s.guidance.route) : "off") + ",\n";
  j += std::string("    \"inclinometers\": ") +
       quoted(n.inclinometer_mode == InclinometerMode::kPendulous ? "pendulous" : "attitude") + "\n  },\n";
  j += "  \"seeds\": [";
  for (int i = 0; i < c.seeds; ++i) j += (i ? ", " : "") + std::to_string(c.first_seed + static_cast<std::uint64_t>(i));
  j += "],\n  \"threads\": " + std::to_string(r.threads) + ",\n  \"wall_s\": ";
  put_number(j, r.wall);
  j += ",\n  \"feedback\": [\n";
  for (std::size_t i = 0; i < r.summaries.size(); ++i) {
    const FeedbackSummary& f = r.summaries[i];
    j += "    {\"source\": " + quoted(to_string(f.feedback)) + ", \"runs\": " + std::to_string(f.runs) +
         ", \"failed\": " + std::to_string(f.failed) + ",\n     \"failures\": [";
    for (std::size_t k = 0; k < f.failures.size(); ++k) j += (k ? ", " : "") + quoted(f.failures[k]);
    j += "],\n     \"metrics\": {\n";
    for (std::size_t k = 0; k < f.metrics.size(); ++k) {
      const MetricSummary& m = f.metrics[k];
      j += "       " + quoted(m.name) + ": {\"mean\": ";
      put_number(j, m.mean);
      j += ", \"sd\": ";
      put_number(j, m.sd);
      j += ", \"min\": ";
      put_number(j, m.min);
      j += ", \"max\": ";
      put_number(j, m.max);
      j += k + 1 < f.metrics.size() ? "},\n" : "}\n";
    }
    j += "     },\n     \"consistency\": {\n";
    for (std::size_t k = 0; k < f.consistency.size(); ++k) {
      const ConsistencySummary& cs = f.consistency[k];
      j += "       " + quoted(cs.name) + ": {\"dof\": " + std::to_string(cs.dof) + ", \"average\": ";
      put_number(j, cs.average);
      j += ", \"lower\": ";
      put_number(j, cs.lower);
      j += ", \"upper\": ";
      put_number(j, cs.upper);
      j += ", \"lower999\": ";
      put_number(j, cs.lower999);
      j += ", \"upper999\": ";
      put_number(j, cs.upper999);
      j += ", \"samples\": " + std::to_string(cs.samples) + ", \"inside\": " + (cs.inside() ? "true" : "false");
      j += std::string(", \"inside999\": ") + (cs.inside999() ? "true" : "false");
      j += k + 1 < f.consistency.size() ? "},\n" : "}\n";
    }
    j += i + 1 < r.summaries.size() ? "     }},\n" : "     }}\n";
  }
  j += "  ]\n}\n";
  return j;
}

std::vector<Combination> verification_combinations() {
  std::vector<Combination> out;
  for (Helicopter h : {Helicopter::kA109, Helicopter::kXCell60})
    for (ControllerKind k : {ControllerKind::kIoLinearising, ControllerKind::kLqr}) out.push_back({h, k});
  return out;
}

MonteCarloConfig for_combination(const MonteCarloConfig& base, const Combination& k) {
  MonteCarloConfig c = base;
  c.helicopter = k.helicopter;
  c.scenario.controller = k.controller;
  if (k.helicopter == Helicopter::kXCell60) {
    c.scenario.theta_cmd = kXCell60ThetaCmd;
    c.scenario.phi_cmd = kXCell60PhiCmd;
  }
  return c;
}

CombinationGoals judge(const MonteCarloResult& r) {
  CombinationGoals g;
  const FeedbackSummary *truth = nullptr, *est = nullptr;
  for (const FeedbackSummary& f : r.summaries) {
    if (f.feedback == FeedbackSource::kTruth) truth = &f;
    if (f.feedback == FeedbackSource::kEstimator) est = &f;
  }
  if (!truth || !est || truth->runs == 0 || est->runs == 0) return g;
  auto mean = [](const FeedbackSummary& f, const char* name) {
    for (const MetricSummary& m : f.metrics)
      if (m.name == name) return m.mean;
    return std::nan("");
  };
  g.theta_ratio = mean(*est, "tracking.theta.rms.deg") / mean(*truth, "tracking.theta.rms.deg");
  g.phi_ratio = mean(*est, "tracking.phi.rms.deg") / mean(*truth, "tracking.phi.rms.deg");
  // A failed run counts against both goals: its figures are not in the means.
  const bool all_ran = truth->failed == 0 && est->failed == 0;
  g.tracking_met = all_ran && g.theta_ratio <= kTrackingRatioGoal && g.phi_ratio <= kTrackingRatioGoal;
  bool any = false;
  for (const ConsistencySummary& cs : est->consistency) {
    if (cs.name.rfind("nees.", 0) != 0) continue;
    any = true;
    if (cs.samples > 0 && cs.inside999()) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %.4g outside [%.4g, %.4g]", cs.name.c_str(), cs.average, cs.lower999,
                  cs.upper999);
    g.nees_outside.push_back(buf);
  }
  g.nees_met = all_ran && any && g.nees_outside.empty();
  g.judged = true;
  return g;
}

std::vector<CombinationResult> run_combinations(const MonteCarloConfig& base, const std::vector<Combination>& ks,
                                                const std::function<void(int, int)>& progress) {
  std::vector<CombinationResult> out;
  const int per = static_cast<int>(base.feedbacks.size()) * base.seeds;
  const int total = per * static_cast<int>(ks.size());
  for (const Combination& k : ks) {
    CombinationResult r;
    r.combination = k;
    r.config = for_combination(base, k);
    const int before = per * static_cast<int>(out.size());
    r.result = progress ? run_monte_carlo(r.config, [&](int done, int) { progress(before + done, total); })
                        : run_monte_carlo(r.config);
    r.goals = judge(r.result);
    out.push_back(std::move(r));
  }
  return out;
}

std::string combinations_json(const std::vector<CombinationResult>& r) {
  std::string j = "{\n\"tool\": \"heliest-results --combinations\",\n\"tracking_ratio_goal\": ";
  put_number(j, kTrackingRatioGoal);
  j += ",\n\"combinations\": [\n";
  for (std::size_t i = 0; i < r.size(); ++i) {
    const CombinationResult& c = r[i];
    const CombinationGoals& g = c.goals;
    j += "{\"helicopter\": " + quoted(to_string(c.combination.helicopter)) +
         ", \"controller\": " + quoted(to_string(c.combination.controller)) + ",\n \"goals\": {\"judged\": ";
    j += g.judged ? "true" : "false";
    j += ", \"theta_ratio\": ";
    put_number(j, g.theta_ratio);
    j += ", \"phi_ratio\": ";
    put_number(j, g.phi_ratio);
    j += std::string(", \"tracking_met\": ") + (g.tracking_met ? "true" : "false") +
         ", \"nees_met\": " + (g.nees_met ? "true" : "false") + ", \"nees_outside\": [";
    for (std::size_t k = 0; k < g.nees_outside.size(); ++k) j += (k ? ", " : "") + quoted(g.nees_outside[k]);
    j += "]},\n \"monte_carlo\": " + to_json(c.config, c.result) + "}";
    j += i + 1 < r.size() ? ",\n" : "\n";
  }
  j += "]\n}\n";
  return j;
}

std::vector<std::string> non_finite(const MonteCarloResult& r) {
  std::vector<std::string> out;
  for (const FeedbackSummary& f : r.summaries) {
    const std::string src = std::string(to_string(f.feedback)) + ": ";
    for (const MetricSummary& m : f.metrics) {
      const std::pair<const char*, double> stats[] = {{"mean", m.mean}, {"sd", m.sd}, {"min", m.min}, {"max", m.max}};
      for (const auto& [stat, v] : stats)
        if (!std::isfinite(v)) out.push_back(src + m.name + " " + stat);
    }
    for (const ConsistencySummary& cs : f.consistency)
      if (!std::isfinite(cs.average)) out.push_back(src + cs.name + " average");
  }
  return out;
}

std::string runs_csv(const MonteCarloResult& r) {
  std::string s = "feedback,seed,ok,wall[s]";
  const RunResult* proto = nullptr;
  for (const RunResult& x : r.runs)
    if (x.ok) {
      proto = &x;
      break;
    }
  if (proto) {
    for (const Metric& m : proto->metrics) s += "," + m.name;
    for (const ChiSquareSum& cs : proto->consistency) s += "," + cs.name + ".average," + cs.name + ".count";
  }
  s += "\n";
  for (const RunResult& x : r.runs) {
    s += std::string(to_string(x.feedback)) + "," + std::to_string(x.seed) + "," + (x.ok ? "1" : "0") + ",";
    put_number(s, x.wall, false);
    if (!x.ok && proto) s.append(proto->metrics.size() + 2 * proto->consistency.size(), ',');
    for (const Metric& m : x.metrics) {
      s += ",";
      put_number(s, m.value, false);
    }
    for (const ChiSquareSum& cs : x.consistency) {
      s += ",";
      put_number(s, cs.average(), false);
      s += "," + std::to_string(cs.count);
    }
    s += "\n";
  }
  return s;
}

}  // namespace heliest_sim

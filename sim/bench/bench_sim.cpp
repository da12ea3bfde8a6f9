// Real-time factor of the paper's scenario: simulated seconds per wall second, reported as the
// counter "rtf". Open loop (the model alone, trim controls held) and the scenario with the controller
// on the truth, on raw sensors, on the library's Estimator and on dead reckoning (the Estimator runs
// beside every feedback source). The BM_XCell60 rows: the same with the small helicopter (its scenario
// with the steps it flies, 10 / -10 deg: tests/sim/test_xcell60.cpp). The *Lqr rows: the estimator in
// the loop with the linear controller (the paper's verification flies both, heliest-results
// --combinations).
#include <benchmark/benchmark.h>

#include <cmath>

#include "heliest_sim/monte_carlo.hpp"
#include "heliest_sim/scenario.hpp"
#include "heliest_sim/trim.hpp"

using namespace heliest_sim;

namespace {

void run_scenario(benchmark::State& state, FeedbackSource f, Helicopter h = Helicopter::kA109,
                  ControllerKind k = ControllerKind::kIoLinearising) {
  const Model m = Model::of(h);
  ScenarioConfig c;
  c.feedback = f;
  c.controller = k;
  if (h == Helicopter::kXCell60) {  // the steps it flies (monte_carlo.hpp)
    c.theta_cmd = kXCell60ThetaCmd;
    c.phi_cmd = kXCell60PhiCmd;
  }
  double simulated = 0;
  for (auto _ : state) {
    ScenarioRunner r(m, c);
    const RunSummary s = r.run();
    if (!s.ok) state.SkipWithError(s.message.c_str());
    simulated += s.simulated;
    benchmark::DoNotOptimize(s);
  }
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_ScenarioTruthFeedback(benchmark::State& s) { run_scenario(s, FeedbackSource::kTruth); }
void BM_ScenarioSensorFeedback(benchmark::State& s) { run_scenario(s, FeedbackSource::kSensors); }
void BM_ScenarioEstimatorFeedback(benchmark::State& s) { run_scenario(s, FeedbackSource::kEstimator); }
void BM_ScenarioDeadReckoningFeedback(benchmark::State& s) { run_scenario(s, FeedbackSource::kDeadReckoning); }

void BM_XCell60ScenarioTruthFeedback(benchmark::State& s) {
  run_scenario(s, FeedbackSource::kTruth, Helicopter::kXCell60);
}
void BM_XCell60ScenarioEstimatorFeedback(benchmark::State& s) {
  run_scenario(s, FeedbackSource::kEstimator, Helicopter::kXCell60);
}

void BM_ScenarioEstimatorFeedbackLqr(benchmark::State& s) {
  run_scenario(s, FeedbackSource::kEstimator, Helicopter::kA109, ControllerKind::kLqr);
}
void BM_XCell60ScenarioEstimatorFeedbackLqr(benchmark::State& s) {
  run_scenario(s, FeedbackSource::kEstimator, Helicopter::kXCell60, ControllerKind::kLqr);
}

// Open loop: the model integrated at the scenario's fixed step with the hover trim held, no controller.
void open_loop_hover(benchmark::State& state, Helicopter h) {
  const Model m = Model::of(h);
  const TrimResult t = trim(m, TrimRequest{});
  const double dt = ScenarioConfig{}.dt;
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  double simulated = 0;
  for (auto _ : state) {
    StateVector x = t.state;
    for (int k = 0; k < steps; ++k) x = rk4_step(m, x, t.controls, dt);
    benchmark::DoNotOptimize(x);
    simulated += 1.0;
  }
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
void BM_OpenLoopHover(benchmark::State& s) { open_loop_hover(s, Helicopter::kA109); }
void BM_XCell60OpenLoopHover(benchmark::State& s) { open_loop_hover(s, Helicopter::kXCell60); }

void model_derivative(benchmark::State& state, Helicopter h) {
  const Model m = Model::of(h);
  const TrimResult t = trim(m, TrimRequest{});
  for (auto _ : state) benchmark::DoNotOptimize(m.derivative(t.state, t.controls));
}
void BM_ModelDerivative(benchmark::State& s) { model_derivative(s, Helicopter::kA109); }
void BM_XCell60ModelDerivative(benchmark::State& s) { model_derivative(s, Helicopter::kXCell60); }

}  // namespace

BENCHMARK(BM_ModelDerivative);
BENCHMARK(BM_OpenLoopHover)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScenarioTruthFeedback)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScenarioSensorFeedback)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScenarioEstimatorFeedback)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScenarioDeadReckoningFeedback)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_XCell60ModelDerivative);
BENCHMARK(BM_XCell60OpenLoopHover)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_XCell60ScenarioTruthFeedback)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_XCell60ScenarioEstimatorFeedback)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScenarioEstimatorFeedbackLqr)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_XCell60ScenarioEstimatorFeedbackLqr)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

// The paper's scenario: from trimmed hover, the controller tracks smooth steps to theta = 20 deg,
// phi = -30 deg, psi = 0, h = 0 while the sensors sample the true motion. The runner integrates the
// model at a fixed step, runs the controller at its rate from the selected feedback source, delivers
// every sensor sample in arrival order to the observers and to a callback, and reports records at
// the log rate.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "heliest/estimator/estimator_config.hpp"
#include "heliest_sim/accuracy.hpp"
#include "heliest_sim/flight_controller.hpp"
#include "heliest_sim/guidance.hpp"
#include "heliest_sim/faults.hpp"
#include "heliest_sim/model.hpp"
#include "heliest_sim/observer.hpp"
#include "heliest_sim/sensors.hpp"

namespace heliest_sim {

enum class FeedbackSource { kTruth, kSensors, kEstimator, kDeadReckoning };
const char* to_string(FeedbackSource f);
bool parse_feedback(const std::string& s, FeedbackSource& out);

struct ScenarioConfig {
  double duration = 5.0;        // s: the aircraft reaches ~19 m/s back-left, inside the trim table's range
  double dt = 2e-3;             // s, fixed RK4 step (500 Hz; tests/sim/test_step_convergence.cpp)
  std::uint64_t seed = 1;
  double control_rate = 100.0;  // Hz
  double log_rate = 100.0;      // Hz
  SensorConfig sensors;
  // Commands (the paper's): theta, phi, psi (rad), h (m), reached by a smooth step.
  double theta_cmd = 20.0 * heliest::deg;
  double phi_cmd = -30.0 * heliest::deg;
  double psi_cmd = 0.0;
  double h_cmd = 0.0;
  double step_start = 0.5, step_duration = 1.5;  // s
  double initial_altitude = 0.0;                 // m (h = -down)
  FeedbackSource feedback = FeedbackSource::kTruth;
  // The library Estimator's mode when its settings are matched to the sensors (no --config file).
  heliest::FilterMode filter = heliest::FilterMode::decoupled;
  bool tilt_aid = false;  // the coupled mode fuses the tilt sensor too ([coupled] tilt_aid)
  bool align_in_flight = true;  // the coupled start's tilt from GPS velocity ([coupled] align_in_flight)
  Alignment alignment = Alignment::kSensors;  // how the library's Estimator starts
  // The attitude-and-height controller (flight_controller.hpp): the paper's input-output
  // linearisation (its gains) or the LQR from the hover linearisation (its Bryson weights; none:
  // the helicopter's default_lqr_weights).
  ControllerKind controller = ControllerKind::kIoLinearising;
  ControllerGains gains;
  std::optional<LqrWeights> lqr;
  // Long flights: when enabled, the guidance outer loop commands theta, phi and psi instead of the
  // step (h stays h_cmd).
  GuidanceConfig guidance;
  FaultPlan faults;  // injected sensor and CAN faults (faults.hpp); none by default
  // The library Estimator's settings (heliest-sim --config FILE), apart from the simulated sensors'
  // models above; none: matched to the simulated sensors (estimator_config(sensors, alignment)).
  std::optional<heliest::EstimatorConfig<double>> estimator;
};

// Empty when the configuration is possible; else what is wrong.
std::string validate(const ScenarioConfig& c);

// The settings the scenario's own Estimator runs with: c.estimator, else matched to the sensors.
heliest::EstimatorConfig<double> estimator_settings(const ScenarioConfig& c);

struct StepRecord {
  double t = 0;
  RigidState truth;
  Euler attitude;
  Vec3 v_n = Vec3::Zero();
  Vec3 gyro_bias = Vec3::Zero();  // the gyros' true bias (rad/s)
  Controls controls = Controls::Zero();
  OutputReference reference;
  // Latest sample of each sensor (arrived by t); absent before the first.
  std::optional<ImuSample> imu;
  std::optional<InclinometerSample> inclinometer;
  std::optional<CompassSample> compass;
  std::optional<GpsSample> gps;
  // What each source would feed back now; absent while it cannot give an estimate.
  std::optional<ObservedState> estimate, dead_reckoning, raw;
  // The estimator observer's full estimate (valid during the callback), null if it runs none.
  const heliest::Estimate<double>* library = nullptr;
};

struct RunSummary {
  bool ok = false;
  std::string message;          // why the run stopped early, if it did
  double simulated = 0;         // s
  double wall = 0;              // s
  double real_time_factor = 0;  // simulated / wall
  // Steady-state tracking errors: max |y_ref - y| over [step end + 1 s, end] (rad, rad, rad, m).
  Vec4 max_steady_error = Vec4::Zero();
  double max_speed = 0;         // m/s
  long samples = 0;
  Controls trim_controls = Controls::Zero();
  // Each source against the truth at the log instants where it gives an estimate.
  Accuracy accuracy;
};

class ScenarioRunner {
 public:
  // m is kept by reference (not copied: runs are many and the model is large) and must outlive
  // the runner; a temporary model does not compile.
  ScenarioRunner(const Model& m, const ScenarioConfig& c);
  ScenarioRunner(const Model&& m, const ScenarioConfig& c) = delete;

  // The estimator and dead-reckoning observers. Not owned. Unless replaced here, every run makes
  // its own EstimatorObserver / DeadReckoningObserver around the library's Estimator, so that
  // they run beside any feedback source.
  void set_observer(FeedbackSource role, Observer* o);
  void on_sample(std::function<void(const SensorSample&)> f) { sample_cb_ = std::move(f); }
  void on_record(std::function<void(const StepRecord&)> f) { record_cb_ = std::move(f); }

  RunSummary run();

 private:
  const Model& m_;
  ScenarioConfig c_;
  Observer* estimator_ = nullptr;
  Observer* dead_reckoning_ = nullptr;
  std::function<void(const SensorSample&)> sample_cb_;
  std::function<void(const StepRecord&)> record_cb_;
};

}  // namespace heliest_sim

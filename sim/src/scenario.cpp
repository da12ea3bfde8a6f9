#include "heliest_sim/scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <sstream>

#include "heliest_sim/estimator_observer.hpp"
#include "heliest_sim/trim.hpp"

namespace heliest_sim {
namespace {


// Extended state: the rigid body plus int w_b dt and int f_b dt for the IMU increments, integrated
// by the same RK4 step so the increments are as accurate as the motion.
using ExtState = Eigen::Matrix<double, kStateSize + 6, 1>;

ExtState ext_derivative(const Model& m, const ExtState& x, const Controls& u) {
  Vec3 f;
  ExtState d;
  d.head<kStateSize>() = m.derivative(x.head<kStateSize>(), u, &f);
  d.segment<3>(kStateSize) = x.segment<3>(10);
  d.segment<3>(kStateSize + 3) = f;
  return d;
}

// k1 = ext_derivative(m, x, u), passed in: the loop already has it (its tail is the specific force
// the accelerometers sample). The stages are the rigid body's alone (the increments' derivatives are
// the stage's rate, its head, and its specific force): no 19-vector temporaries per stage.
ExtState ext_rk4(const Model& m, const ExtState& x, const ExtState& k1, const Controls& u, double dt) {
  const StateVector x0 = x.head<kStateSize>();
  Vec3 f2, f3, f4;
  const StateVector k2 = m.derivative(x0 + 0.5 * dt * k1.head<kStateSize>(), u, &f2);
  const StateVector k3 = m.derivative(x0 + 0.5 * dt * k2, u, &f3);
  const StateVector k4 = m.derivative(x0 + dt * k3, u, &f4);
  // The stage rates: the head's w_b at each stage (k1's tail already holds its own).
  const Vec3 w2 = x0.segment<3>(10) + 0.5 * dt * k1.segment<3>(10);
  const Vec3 w3 = x0.segment<3>(10) + 0.5 * dt * k2.segment<3>(10);
  const Vec3 w4 = x0.segment<3>(10) + dt * k3.segment<3>(10);
  ExtState n;
  n.head<kStateSize>() = x0 + dt / 6.0 * (k1.head<kStateSize>() + 2.0 * k2 + 2.0 * k3 + k4);
  n.segment<3>(kStateSize) = x.segment<3>(kStateSize) +
                             dt / 6.0 * (k1.segment<3>(kStateSize) + 2.0 * w2 + 2.0 * w3 + w4);
  n.segment<3>(kStateSize + 3) = x.segment<3>(kStateSize + 3) +
                                 dt / 6.0 * (k1.segment<3>(kStateSize + 3) + 2.0 * f2 + 2.0 * f3 + f4);
  n.segment<4>(6).normalize();
  return n;
}

// True when rate divides the simulation rate to within rounding, so samples fall on steps.
bool on_grid(double rate, double dt) {
  const double n = 1.0 / (rate * dt);
  return std::abs(n - std::round(n)) < 1e-6 && std::round(n) >= 1;
}

// Errors of each source at one log instant. Filter's bias from the library's estimate (none from a
// replacement observer: then its bias error is not counted); dead reckoning and raw sensors use the
// gyros uncorrected, i.e. a zero bias estimate.
void accumulate(const StepRecord& r, bool tracking, Accuracy& a) {
  const TruthSample truth{r.attitude, r.truth.p_n, r.v_n, r.gyro_bias};
  const Vec3 zero = Vec3::Zero();
  if (r.estimate) a.filter.add(*r.estimate, r.library ? &r.library->gyro_bias : nullptr, truth);
  if (r.dead_reckoning) a.dead_reckoning.add(*r.dead_reckoning, &zero, truth);
  if (r.raw) a.raw.add(*r.raw, &zero, truth);
  if (tracking) a.tracking.add(Eigen::Vector2d(r.reference.y(0) - r.attitude.theta, r.reference.y(1) - r.attitude.phi));
}

}  // namespace

const char* to_string(FeedbackSource f) {
  switch (f) {
    case FeedbackSource::kTruth: return "truth";
    case FeedbackSource::kSensors: return "sensors";
    case FeedbackSource::kEstimator: return "estimator";
    case FeedbackSource::kDeadReckoning: return "dead_reckoning";
  }
  return "?";
}

bool parse_feedback(const std::string& s, FeedbackSource& out) {
  for (FeedbackSource f : {FeedbackSource::kTruth, FeedbackSource::kSensors, FeedbackSource::kEstimator,
                           FeedbackSource::kDeadReckoning}) {
    if (s == to_string(f)) {
      out = f;
      return true;
    }
  }
  return false;
}

std::string validate(const ScenarioConfig& c) {
  std::ostringstream e;
  auto positive = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0)) e << name << " must be a positive number (got " << v << "); ";
  };
  auto nonneg = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0)) e << name << " must be >= 0 (got " << v << "); ";
  };
  positive("duration", c.duration);
  positive("dt", c.dt);
  positive("control-rate", c.control_rate);
  positive("log-rate", c.log_rate);
  positive("imu-rate", c.sensors.imu_rate);
  positive("inclinometer-rate", c.sensors.inclinometer_rate);
  positive("compass-rate", c.sensors.compass_rate);
  positive("gps-rate", c.sensors.gps_rate);
  nonneg("gps-latency", c.sensors.gps_latency);
  nonneg("sigma-r", c.sensors.sigma_r);
  nonneg("sigma-w", c.sensors.sigma_w);
  nonneg("sigma-q", c.sensors.sigma_q);
  nonneg("sigma-attitude", c.sensors.sigma_attitude);
  nonneg("sigma-gps", c.sensors.sigma_gps);
  nonneg("sigma-gps-velocity", c.sensors.sigma_gps_velocity);
  nonneg("step-start", c.step_start);
  nonneg("step-duration", c.step_duration);
  if (!c.sensors.gyro_initial_bias.allFinite()) e << "gyro-bias must be finite; ";
  if (!e.str().empty()) return e.str();
  if (c.dt > 0.01) e << "dt " << c.dt << " s is too coarse for the model (at most 0.01 s); ";
  const std::pair<const char*, double> rates[] = {{"control-rate", c.control_rate},
                                                  {"log-rate", c.log_rate},
                                                  {"imu-rate", c.sensors.imu_rate},
                                                  {"inclinometer-rate", c.sensors.inclinometer_rate},
                                                  {"compass-rate", c.sensors.compass_rate},
                                                  {"gps-rate", c.sensors.gps_rate}};
  for (const auto& [name, r] : rates) {
    if (!on_grid(r, c.dt)) e << name << " " << r << " Hz does not divide the simulation rate " << 1.0 / c.dt << " Hz; ";
  }
  // Commands the aircraft cannot hold: beyond +-60 deg of bank or +-45 deg of pitch.
  if (!(std::abs(c.theta_cmd) <= 45 * heliest::deg)) e << "theta command beyond +-45 deg; ";
  if (!(std::abs(c.phi_cmd) <= 60 * heliest::deg)) e << "phi command beyond +-60 deg; ";
  if (!std::isfinite(c.psi_cmd) || !std::isfinite(c.h_cmd)) e << "psi/h commands must be finite; ";
  e << validate(c.guidance);
  if (c.estimator && heliest::validate(*c.estimator) != heliest::Status::ok)
    e << "the estimator settings are rejected by heliest::validate(EstimatorConfig); ";
  return e.str();
}

heliest::EstimatorConfig<double> estimator_settings(const ScenarioConfig& c) {
  if (c.estimator) return *c.estimator;
  heliest::EstimatorConfig<double> e = estimator_config(c.sensors, c.alignment);
  e.filter = c.filter;
  e.coupled.tilt_aid = c.tilt_aid;
  e.coupled.align_in_flight = c.align_in_flight;
  return e;
}

ScenarioRunner::ScenarioRunner(const Model& m, const ScenarioConfig& c) : m_(m), c_(c) {}

void ScenarioRunner::set_observer(FeedbackSource role, Observer* o) {
  if (role == FeedbackSource::kEstimator) estimator_ = o;
  if (role == FeedbackSource::kDeadReckoning) dead_reckoning_ = o;
}

RunSummary ScenarioRunner::run() {
  RunSummary sum;
  const std::string bad = validate(c_);
  if (!bad.empty()) {
    sum.message = "impossible scenario: " + bad.substr(0, bad.size() - 2);  // drop the last "; "
    return sum;
  }
  TruthObserver truth_obs;
  RawSensorObserver raw_obs;
  // The library's Estimator runs beside every feedback source (fresh per run: runs are independent).
  EstimatorObserver own_estimator(estimator_settings(c_), c_.alignment);
  DeadReckoningObserver own_dead_reckoning(own_estimator);
  Observer* const estimator = estimator_ ? estimator_ : &own_estimator;
  Observer* const dead_reckoning = dead_reckoning_ ? dead_reckoning_ : &own_dead_reckoning;
  Observer* feedback = nullptr;
  switch (c_.feedback) {
    case FeedbackSource::kTruth: feedback = &truth_obs; break;
    case FeedbackSource::kSensors: feedback = &raw_obs; break;
    case FeedbackSource::kEstimator: feedback = estimator; break;
    case FeedbackSource::kDeadReckoning: feedback = dead_reckoning; break;
  }
  std::vector<Observer*> observers = {&truth_obs, &raw_obs, estimator};
  if (dead_reckoning != &own_dead_reckoning) observers.push_back(dead_reckoning);
  else if (estimator != &own_estimator) observers.push_back(&own_estimator);  // the dead reckoning it reads

  TrimRequest treq;
  treq.altitude = c_.initial_altitude;
  const TrimResult tr = trim(m_, treq);
  if (!tr.ok) {
    sum.message = "hover trim failed: " + tr.message;
    return sum;
  }
  sum.trim_controls = tr.controls;
  const long control_every = std::lround(1.0 / (c_.control_rate * c_.dt));
  FlightController ctl(c_.controller, m_, tr, c_.gains, c_.lqr ? *c_.lqr : default_lqr_weights(m_.helicopter()),
                       control_every * c_.dt);
  if (const std::string why = ctl.problem(); !why.empty()) {
    sum.message = why;
    return sum;
  }
  SmoothStep step;
  step.y0 = Vec4(tr.attitude.theta, tr.attitude.phi, 0.0, c_.initial_altitude);
  step.y1 = Vec4(c_.theta_cmd, c_.phi_cmd, c_.psi_cmd, c_.h_cmd);
  step.t0 = c_.step_start;
  step.duration = c_.step_duration;
  // Guidance (long flights) replaces the step; its reference is held between control updates.
  std::optional<Guidance> guidance;
  if (c_.guidance.enabled) guidance.emplace(c_.guidance, tr.attitude, c_.h_cmd);
  OutputReference guided = guidance ? guidance->initial() : OutputReference{};

  SensorConfig sensor_config = c_.sensors;
  sensor_config.rotor = {m_.main_rotor_speed(), m_.main_rotor_blades()};
  SensorSuite sensors(sensor_config, c_.seed);
  FaultInjector injector(c_.faults.faults);
  ExtState x = ExtState::Zero();
  x.head<kStateSize>() = tr.state;
  Controls u = tr.controls;

  const long steps = std::lround(c_.duration / c_.dt);
  const long log_every = std::lround(1.0 / (c_.log_rate * c_.dt));
  const double steady_from = c_.step_start + c_.step_duration + 1.0;

  std::vector<SensorSample> fresh;
  std::deque<SensorSample> pending;  // produced, not yet arrived (latency), in arrival order
  StepRecord rec;
  auto deliver = [&](const SensorSample& s) {
    ++sum.samples;
    if (sample_cb_) sample_cb_(s);
    std::visit([&](const auto& v) {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, ImuSample>) rec.imu = v;
      if constexpr (std::is_same_v<T, InclinometerSample>) rec.inclinometer = v;
      if constexpr (std::is_same_v<T, CompassSample>) rec.compass = v;
      if constexpr (std::is_same_v<T, GpsSample>) rec.gps = v;
    }, s);
    for (Observer* o : observers) o->on_sample(s);
  };
  for (Observer* o : observers) o->on_start(0.0, RigidState::from_vector(x.head<kStateSize>()));

  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k <= steps; ++k) {
    const double t = k * c_.dt;
    const RigidState s = RigidState::from_vector(x.head<kStateSize>());
    if (!x.allFinite() || s.v_b.norm() > 120.0) {
      std::ostringstream os;
      os << "the aircraft left the model's validity at t = " << t << " s (speed " << s.v_b.norm() << " m/s)";
      sum.message = os.str();
      return sum;
    }
    truth_obs.on_truth(t, s);
    // Sensors sample the truth at this instant; samples arrive now or after their latency.
    SensorTruth st;
    st.t = t;
    st.state = s;
    ExtState k1 = ext_derivative(m_, x, u);
    st.specific_force = k1.tail<3>();
    st.int_rate = x.segment<3>(kStateSize);
    st.int_specific_force = x.segment<3>(kStateSize + 3);
    fresh.clear();
    sensors.sample(st, fresh);
    injector.apply(fresh);  // outages, spikes, bias jumps, stuck values
    for (SensorSample& f : fresh) {
      const auto at = std::upper_bound(pending.begin(), pending.end(), arrival_time(f),
                                       [](double a, const SensorSample& p) { return a < arrival_time(p); });
      pending.insert(at, std::move(f));
    }
    while (!pending.empty() && arrival_time(pending.front()) <= t + 1e-9) {
      deliver(pending.front());
      pending.pop_front();
    }

    OutputReference ref = guidance ? guided : step.at(t);
    if (k % control_every == 0) {
      ObservedState o;
      if (feedback->estimate(t, o)) {
        if (guidance) ref = guided = guidance->update(t, o, control_every * c_.dt);
        const Controls next = ctl.update(o, ref, u);
        if (next != u) {
          u = next;
          k1 = ext_derivative(m_, x, u);
        }
      }
    }
    const bool log_now = k % log_every == 0, steady = t >= steady_from - 1e-9;
    const Euler e = log_now || steady ? euler_from_quaternion(s.q_nb) : Euler{};
    const Vec3 v_n = s.q_nb * s.v_b;
    sum.max_speed = std::max(sum.max_speed, v_n.norm());
    if (steady) {
      Vec4 err = ref.y - Vec4(e.theta, e.phi, e.psi, -s.p_n.z());
      err(2) = heliest::wrap_pi(err(2));
      sum.max_steady_error = sum.max_steady_error.cwiseMax(err.cwiseAbs());
    }
    if (log_now) {
      rec.t = t;
      rec.truth = s;
      rec.attitude = e;
      rec.v_n = v_n;
      rec.gyro_bias = sensors.gyro_bias() + injector.bias_offset(t);
      rec.controls = u;
      rec.reference = ref;
      rec.library = estimator->library_estimate();
      const auto observe = [t](const Observer* o) {
        ObservedState os;
        return o->estimate(t, os) ? std::optional<ObservedState>(os) : std::nullopt;
      };
      rec.estimate = observe(estimator);
      rec.dead_reckoning = observe(dead_reckoning);
      rec.raw = observe(&raw_obs);
      accumulate(rec, t >= c_.step_start - 1e-9, sum.accuracy);
      if (record_cb_) record_cb_(rec);
    }
    if (k < steps) x = ext_rk4(m_, x, k1, u, c_.dt);
  }
  sum.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sum.simulated = steps * c_.dt;
  sum.real_time_factor = sum.wall > 0 ? sum.simulated / sum.wall : 0;
  sum.ok = true;
  return sum;
}

}  // namespace heliest_sim

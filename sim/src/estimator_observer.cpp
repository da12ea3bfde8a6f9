#include "heliest_sim/estimator_observer.hpp"

#include <cmath>

namespace heliest_sim {

const char* to_string(Alignment a) { return a == Alignment::kTruth ? "truth" : "sensors"; }

bool parse_alignment(const std::string& s, Alignment& out) {
  if (s == "sensors") out = Alignment::kSensors;
  else if (s == "truth") out = Alignment::kTruth;
  else return false;
  return true;
}

heliest::EstimatorConfig<double> estimator_config(const SensorConfig& s) {
  heliest::EstimatorConfig<double> c;
  auto set = [](double& target, double v) {
    if (v > 0) target = v;
  };
  set(c.attitude.sigma_r, s.sigma_r);
  set(c.attitude.sigma_w, s.sigma_w);
  set(c.attitude.sigma_inclinometer, s.sigma_attitude);
  set(c.attitude.sigma_compass, s.sigma_attitude);
  set(c.translation.sigma_q, s.sigma_q);
  set(c.translation.sigma_gps, s.sigma_gps);
  c.imu_period_us = heliest::from_seconds(1.0 / s.imu_rate);
  c.attitude_sensor_period_us = heliest::from_seconds(1.0 / std::max(s.inclinometer_rate, s.compass_rate));
  c.gps_period_us = heliest::from_seconds(1.0 / s.gps_rate);
  c.translation.gps_period = 1.0 / s.gps_rate;
  // The coupled mode's world is the simulator's: a flat Earth of constant gravity that does not turn.
  c.coupled.nav.flat_gravity = heliest::g0;
  c.coupled.nav.earth_rotation = false;
  return c;
}

heliest::Quaternion<double> jpl_quaternion(const Eigen::Quaterniond& q_nb) {
  const Euler e = euler_from_quaternion(q_nb);
  return heliest::quaternion_from_euler(e).canonical();
}

// With a known start the initial covariance is that of a good ground alignment, not the library's
// wide default (with which the first inclinometer sample would pull the attitude to its noise);
// the gyro bias stays unknown.
heliest::EstimatorConfig<double> estimator_config(const SensorConfig& sensors, Alignment align) {
  heliest::EstimatorConfig<double> c = estimator_config(sensors);
  if (align == Alignment::kTruth) {
    c.attitude.initial_sigma_attitude = 1e-3;   // rad
    c.translation.initial_sigma_position = 0.01;  // m
    c.translation.initial_sigma_velocity = 0.01;  // m/s
  }
  return c;
}

EstimatorObserver::EstimatorObserver(const SensorConfig& sensors, Alignment align)
    : estimator_(estimator_config(sensors, align)), align_(align) {}

EstimatorObserver::EstimatorObserver(const heliest::EstimatorConfig<double>& config, Alignment align)
    : estimator_(config), align_(align) {}

void EstimatorObserver::on_start(double, const RigidState& s) {
  if (align_ != Alignment::kTruth) return;
  const Vec3 v_n = s.q_nb.toRotationMatrix() * s.v_b;
  estimator_.initialise(jpl_quaternion(s.q_nb), s.p_n, v_n);
}

void EstimatorObserver::on_sample(const SensorSample& sample) {
  heliest::TimeUs now = 0;  // the simulation time the sample arrives at: the loop's clock
  std::visit([&](const auto& v) {
    using T = std::decay_t<decltype(v)>;
    const heliest::TimeUs us = heliest::from_seconds(v.t_valid);
    now = heliest::from_seconds(v.t_arrival);
    if constexpr (std::is_same_v<T, ImuSample>) {
      heliest::ImuSample<double> s;
      s.time_us = us;
      s.dt = v.dt;
      s.delta_theta = v.delta_theta;
      s.delta_velocity = v.delta_velocity;
      estimator_.push(s);
      measured_rate_ = v.rate();
    } else if constexpr (std::is_same_v<T, InclinometerSample>) {
      estimator_.push(heliest::InclinometerSample<double>{us, v.roll, v.pitch});
    } else if constexpr (std::is_same_v<T, CompassSample>) {
      estimator_.push(heliest::CompassSample<double>{us, v.yaw});
    } else {
      heliest::GpsSample<double> s;
      s.time_us = us;
      s.position = v.position;
      if (v.velocity_sigma > 0) {
        s.velocity = v.velocity;
        s.velocity_sigma = v.velocity_sigma;
      }
      estimator_.push(s);
    }
  }, sample);
  // One step per IMU sample; after an aiding sample the step takes no IMU sample and only fuses what
  // is due, so an attitude sample arriving with (just after) its IMU step is used at once.
  estimator_.step(now);
}

bool EstimatorObserver::estimate(double t, ObservedState& out) const {
  if (!navigating()) return false;
  const heliest::Estimate<double>& e = estimator_.estimate();
  out.t = t;
  out.attitude = e.euler;
  out.w_b = e.rate;
  out.p_n = e.position;
  out.v_n = e.velocity;
  return true;
}

bool DeadReckoningObserver::estimate(double t, ObservedState& out) const {
  if (!e_.navigating()) return false;
  const heliest::Estimate<double>& e = e_.estimator().estimate();
  out.t = t;
  out.attitude = heliest::euler_from_quaternion(e.dr_attitude);
  out.w_b = e_.measured_rate();
  out.p_n = e.dr_position;
  out.v_n = e.dr_velocity;
  return true;
}

}  // namespace heliest_sim

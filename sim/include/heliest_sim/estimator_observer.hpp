// The library's Estimator as the controller's feedback (the paper's Figure 5): every sensor sample
// is handed to a heliest::Estimator<double> at its arrival time with its time of validity as the
// time tag (so GPS latency is the estimator's business), step(now) runs after every sample with its
// arrival time as now (the simulation clock is the sensors' clock), and the
// controller reads the filters' estimate (EstimatorObserver) or the dead reckoning the estimator
// runs beside them (DeadReckoningObserver: gyros alone for attitude, no bias estimate;
// accelerometers rotated by that attitude).
#pragma once

#include <cstdint>
#include <string>

#include "heliest/estimator/estimator.hpp"
#include "heliest_sim/observer.hpp"

namespace heliest_sim {

// The estimator's settings from the simulated sensors' (a matched filter): noise figures and
// nominal periods. A noise figure of zero in the simulation keeps the library's default (the filter
// still needs positive noise).
heliest::EstimatorConfig<double> estimator_config(const SensorConfig& s);
// What EstimatorObserver(sensors, align) runs with: estimator_config(s), and with a known start
// (Alignment::kTruth) the initial covariance of a good ground alignment.
heliest::EstimatorConfig<double> estimator_config(const SensorConfig& s, Alignment align);

// JPL quaternion (navigation to body, q4 scalar) of a simulator attitude.
heliest::Quaternion<double> jpl_quaternion(const Eigen::Quaterniond& q_nb);

class EstimatorObserver final : public Observer {
 public:
  explicit EstimatorObserver(const SensorConfig& sensors, Alignment align = Alignment::kSensors);
  // With given settings (heliest-sim --config): used as they are, whatever the start.
  EstimatorObserver(const heliest::EstimatorConfig<double>& config, Alignment align);

  std::string name() const override { return "estimator"; }
  void on_start(double t, const RigidState& s) override;
  void on_sample(const SensorSample& s) override;
  // Attitude, bias-corrected rate, position and velocity of the filters, once both are running.
  bool estimate(double t, ObservedState& out) const override;
  const heliest::Estimate<double>* library_estimate() const override { return &estimator_.estimate(); }

  bool navigating() const { return estimator_.mode() == heliest::EstimatorMode::navigating; }
  const heliest::Estimator<double>& estimator() const { return estimator_; }
  // The last IMU sample's mean rate, as measured (bias included): dead reckoning's body rate.
  const Vec3& measured_rate() const { return measured_rate_; }

 private:
  heliest::Estimator<double> estimator_;
  Alignment align_;
  Vec3 measured_rate_ = Vec3::Zero();
};

// Reads the dead reckoning of an EstimatorObserver; it consumes no samples itself (the estimator
// it reads must be plugged in beside it).
class DeadReckoningObserver final : public Observer {
 public:
  explicit DeadReckoningObserver(const EstimatorObserver& e) : e_(e) {}
  std::string name() const override { return "dead_reckoning"; }
  void on_sample(const SensorSample&) override {}
  bool estimate(double t, ObservedState& out) const override;
  const heliest::Estimate<double>* library_estimate() const override { return e_.library_estimate(); }

 private:
  const EstimatorObserver& e_;
};

}  // namespace heliest_sim

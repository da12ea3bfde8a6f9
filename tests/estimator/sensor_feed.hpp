#pragma once
// Noisy sensors on an analytic trajectory, with the paper's noise figures, as Estimator samples.

#include <cmath>
#include <cstdint>

#include "heliest/estimator/samples.hpp"
#include "flight.hpp"

namespace heliest::test {

struct SensorFeed {
  Flight tr;
  Rng rng;
  double sigma_r = 0.009 * heliest::pi / 180, sigma_w = 0.0005012 * heliest::pi / 180;  // gyro
  double sigma_q = 0.05;       // accelerometer velocity random walk, m/s/sqrt(s)
  double sigma_att = 0.01;     // inclinometers and compass, rad
  double sigma_gps = 0.07;     // m
  Eigen::Vector3d bias;        // true gyro bias (walks)
  double dt = 0.01;

  SensorFeed(std::uint64_t seed, const Eigen::Vector3d& b0) : rng(seed), bias(b0) {}

  static TimeUs us(double t) { return TimeUs(std::llround(t * 1e6)); }

  template <typename S>
  ImuSample<S> imu(int k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    const Eigen::Vector3d xi = rng.normal3();
    const Eigen::Vector3d db = sigma_w * std::sqrt(dt) * xi;
    const Eigen::Vector3d bias_integral = bias * dt + sigma_w * std::pow(dt, 1.5) * (xi / 2 + rng.normal3() / std::sqrt(12.0));
    bias += db;
    ImuSample<S> s;
    s.time_us = us(t1);
    s.dt = S(dt);
    s.delta_theta = (tr.delta_theta(t0, t1) + bias_integral + sigma_r * std::sqrt(dt) * rng.normal3()).cast<S>();
    s.delta_velocity = (tr.delta_velocity(t0, t1) + sigma_q * std::sqrt(dt) * rng.normal3()).cast<S>();
    return s;
  }
  template <typename S>
  InclinometerSample<S> inclinometer(double t) {
    const auto e = tr.euler(t);
    return {us(t), S(e.phi + sigma_att * rng.normal()), S(e.theta + sigma_att * rng.normal())};
  }
  template <typename S>
  CompassSample<S> compass(double t) {
    return {us(t), S(wrap_pi(tr.euler(t).psi + sigma_att * rng.normal()))};
  }
  template <typename S>
  GpsSample<S> gps(double t) {
    GpsSample<S> g;
    g.time_us = us(t);
    g.position = (tr.position(t) + sigma_gps * rng.normal3()).cast<S>();
    return g;
  }
};

}  // namespace heliest::test

#pragma once
// An analytic flight for the estimator tests: position, velocity and acceleration in NED and Euler
// angles with their rates, all in closed form; body rates and specific force follow exactly, and IMU
// increments are their integrals by the support library's Gauss-Legendre quadrature (one panel).
// The translation tests' truths (support/trajectory.hpp) fly other shapes through the same
// quadrature and gravity.

#include <cmath>

#include "heliest/math/euler.hpp"
#include "support.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {

struct Flight {
  // A turn at speed V and turn rate Om, climbing at climb m/s, with rolling and pitching about a bank.
  // Om = 0 and V = 0 give the constant-acceleration case through a0.
  double V = 20.0, Om = 0.1, climb = 0.5;
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();  // extra constant acceleration
  double roll0 = 0.2, roll_amp = 0.1, roll_w = 0.5, pitch_amp = 0.05, pitch_w = 0.7, yaw0 = 0.3;

  Eigen::Vector3d position(double t) const {
    Eigen::Vector3d p;
    if (Om != 0) p << V / Om * std::sin(Om * t), V / Om * (1 - std::cos(Om * t)), -climb * t;
    else p << V * t, 0, -climb * t;
    return p + 0.5 * a0 * t * t;
  }
  Eigen::Vector3d velocity(double t) const {
    return Eigen::Vector3d(V * std::cos(Om * t), V * std::sin(Om * t), -climb) + a0 * t;
  }
  Eigen::Vector3d acceleration(double t) const {
    return Eigen::Vector3d(-V * Om * std::sin(Om * t), V * Om * std::cos(Om * t), 0) + a0;
  }
  Euler<double> euler(double t) const {
    return {roll0 + roll_amp * std::sin(roll_w * t), pitch_amp * std::sin(pitch_w * t), wrap_pi(yaw0 + Om * t)};
  }
  Quaternion<double> attitude(double t) const { return quaternion_from_euler(euler(t)); }
  /// Body rate from the Euler rates: w = E^-1 (phi_dot, theta_dot, psi_dot).
  Eigen::Vector3d rate(double t) const {
    const Euler<double> e = euler(t);
    const double pd = roll_amp * roll_w * std::cos(roll_w * t), td = pitch_amp * pitch_w * std::cos(pitch_w * t), yd = Om;
    const double sf = std::sin(e.phi), cf = std::cos(e.phi), st = std::sin(e.theta), ct = std::cos(e.theta);
    return {pd - yd * st, td * cf + yd * sf * ct, -td * sf + yd * cf * ct};
  }
  /// Specific force in body axes: f_b = C(q) (a_n - g_n).
  Eigen::Vector3d specific_force(double t) const {
    return attitude(t).rotation_matrix() * (acceleration(t) - gravity_ned());
  }

  Eigen::Vector3d delta_theta(double t0, double t1) const {
    return gauss_legendre(t0, t1, 1, [this](double t) { return rate(t); });
  }
  Eigen::Vector3d delta_velocity(double t0, double t1) const {
    return gauss_legendre(t0, t1, 1, [this](double t) { return specific_force(t); });
  }
};

}  // namespace heliest::test

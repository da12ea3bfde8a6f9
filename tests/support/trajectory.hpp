#pragma once
// Analytic flight truth: NED position, velocity and acceleration in closed form with the exact body
// attitude, what a perfect strapdown accelerometer measures and accumulates, and the quadrature that
// integrates it. Built from Eigen's angle-axis in double, independent of heliest's own code.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "heliest/common/constants.hpp"

namespace heliest::test {

using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;

/// Gravity in NED, m/s^2.
inline Vec3d gravity_ned() { return Vec3d(0.0, 0.0, heliest::g0); }

/// The integral of an Eigen-vector-valued f over [t0, t1]: 5-point Gauss-Legendre on `panels` equal panels (exact for
/// polynomials of degree 9 per panel; far below any filter effect for the smooth truths here).
template <typename F>
auto gauss_legendre(double t0, double t1, int panels, const F& f) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                              0.2369268850561891};
  using R = decltype(f(t0));
  const double h = (t1 - t0) / panels;
  R sum = R::Zero();
  for (int p = 0; p < panels; ++p) {
    const double c = t0 + (p + 0.5) * h;
    for (int i = 0; i < 5; ++i) sum += 0.5 * h * w[i] * f(c + 0.5 * h * x[i]);
  }
  return sum;
}

/// R = Rz(psi) Ry(theta) Rx(phi), body to NED, built from Eigen's angle-axis (not heliest's code).
inline Mat3d body_to_ned(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Vec3d::UnitZ()) * Eigen::AngleAxisd(theta, Vec3d::UnitY()) *
          Eigen::AngleAxisd(phi, Vec3d::UnitX()))
      .toRotationMatrix();
}

/// An analytic trajectory: NED position, velocity, acceleration and the exact body attitude.
struct Trajectory {
  virtual ~Trajectory() = default;
  virtual Vec3d position(double t) const = 0;
  virtual Vec3d velocity(double t) const = 0;
  virtual Vec3d acceleration(double t) const = 0;
  virtual Mat3d attitude(double t) const = 0;  ///< body to NED
  /// What a perfect accelerometer measures: f_b = R^T (a - g_n).
  Vec3d specific_force(double t) const { return attitude(t).transpose() * (acceleration(t) - gravity_ned()); }
  /// What a perfect strapdown accelerometer accumulates over [t0, t1]: the integral of f_b(t), each
  /// sample in the body axes of its instant. 5-point Gauss-Legendre over 4 panels (error far below
  /// any filter effect).
  Vec3d delta_velocity(double t0, double t1) const {
    return gauss_legendre(t0, t1, 4, [this](double t) { return specific_force(t); });
  }
};

/// Constant NED acceleration, attitude turning at a constant body rate about a fixed axis.
struct ConstantAcceleration : Trajectory {
  Vec3d r0{10.0, -5.0, -30.0}, v0{5.0, 2.0, -1.0}, a{0.5, -0.3, 0.2};
  Vec3d axis = Vec3d(0.3, -0.5, 0.8).normalized();
  double rate = 0.0;  ///< rad/s; 0 keeps the attitude constant
  Mat3d R0 = body_to_ned(0.1, -0.05, 0.7);
  Vec3d position(double t) const override { return r0 + v0 * t + 0.5 * a * t * t; }
  Vec3d velocity(double t) const override { return v0 + a * t; }
  Vec3d acceleration(double) const override { return a; }
  Mat3d attitude(double t) const override { return R0 * Eigen::AngleAxisd(rate * t, axis).toRotationMatrix(); }
};

/// A coordinated turn (bank for the centripetal acceleration, heading along the track) of radius
/// 50 m at 10 m/s, with a climb-descent oscillation, and roll and pitch oscillating on top.
struct CoordinatedTurn : Trajectory {
  double V = 10.0, radius = 50.0, omega = V / radius;
  double climb = 2.0, climb_rate = 0.5;  ///< D = -20 - climb sin(climb_rate t)
  Vec3d position(double t) const override {
    return Vec3d(radius * std::sin(omega * t), radius * (1.0 - std::cos(omega * t)),
                 -20.0 - climb * std::sin(climb_rate * t));
  }
  Vec3d velocity(double t) const override {
    return Vec3d(V * std::cos(omega * t), V * std::sin(omega * t), -climb * climb_rate * std::cos(climb_rate * t));
  }
  Vec3d acceleration(double t) const override {
    return Vec3d(-V * omega * std::sin(omega * t), V * omega * std::cos(omega * t),
                 climb * climb_rate * climb_rate * std::sin(climb_rate * t));
  }
  Mat3d attitude(double t) const override {
    const double phi = std::atan(V * omega / heliest::g0) + 0.1 * std::sin(1.3 * t);
    const double theta = 0.05 + 0.08 * std::sin(0.7 * t);
    return body_to_ned(phi, theta, omega * t);
  }
};

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> cast3(const Vec3d& v) {
  return v.cast<Scalar>();
}
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> cast33(const Mat3d& m) {
  return m.cast<Scalar>();
}


}  // namespace heliest::test

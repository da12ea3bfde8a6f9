#pragma once
// The coupled filter's test flight: an analytic banked turn on the rotating Earth, what its gyros and
// accelerometers measure and accumulate (Gauss-Legendre, support/trajectory.hpp), and its truth in
// the filter's state.

#include <cmath>

#include "heliest/ins/ins_nominal.hpp"
#include "heliest/ins/normal_gravity.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Quatd = heliest::Quaternion<double>;
using State = heliest::ins::NominalState<double>;
using Vec15 = Eigen::Matrix<double, 15, 1>;

// An analytic flight: a banked turn of 25 m radius at 8 m/s with roll and pitch oscillating on top and a
// climb, on the rotating Earth at 34 deg. Body to NED R = Rz(psi) Ry(theta) Rx(phi); the body rates
// from the Euler angles' rates.
struct Flight {

  heliest::ins::NavFrame<double> nav;
  double V = 8.0, radius = 25.0, omega = V / radius;
  Flight() {
    nav.latitude = 34.0 * heliest::deg;
    nav.height = 150.0;
  }
  Vector3d position(double t) const {
    return {radius * std::sin(omega * t), radius * (1 - std::cos(omega * t)), -10.0 - 3.0 * std::sin(0.4 * t)};
  }
  Vector3d velocity(double t) const {
    return {V * std::cos(omega * t), V * std::sin(omega * t), -1.2 * std::cos(0.4 * t)};
  }
  Vector3d acceleration(double t) const {
    return {-V * omega * std::sin(omega * t), V * omega * std::cos(omega * t), 0.48 * std::sin(0.4 * t)};
  }
  Vector3d euler(double t) const {  // phi, theta, psi
    return {std::atan(V * omega / 9.8) + 0.15 * std::sin(2.3 * t), 0.05 + 0.1 * std::sin(1.7 * t), omega * t};
  }
  Vector3d euler_rate(double t) const {
    return {0.15 * 2.3 * std::cos(2.3 * t), 0.1 * 1.7 * std::cos(1.7 * t), omega};
  }
  Matrix3d attitude(double t) const {
    const Vector3d e = euler(t);
    return body_to_ned(e.x(), e.y(), e.z());
  }
  /// What the gyros measure: the body rate relative to NED plus the Earth's rate, in body axes.
  Vector3d gyro(double t) const {
    const Vector3d e = euler(t), d = euler_rate(t);
    const double sp = std::sin(e.x()), cp = std::cos(e.x()), st = std::sin(e.y()), ct = std::cos(e.y());
    const Vector3d w_nb(d.x() - d.z() * st, d.y() * cp + d.z() * sp * ct, -d.y() * sp + d.z() * cp * ct);
    return w_nb + attitude(t).transpose() * nav.earth_rate();
  }
  /// What the accelerometers measure: R^T (a - g + 2 W x v).
  Vector3d accel(double t) const {
    return attitude(t).transpose() *
           (acceleration(t) - nav.gravity(position(t)) + 2.0 * nav.earth_rate().cross(velocity(t)));
  }
  State truth(double t) const {
    State x;
    x.q = Quatd::from_rotation_matrix(attitude(t).transpose());
    x.v = velocity(t);
    x.p = position(t);
    return x;
  }
  Vector3d dtheta(double t0, double t1) const {
    return gauss_legendre(t0, t1, 4, [this](double t) { return gyro(t); });
  }
  Vector3d dv(double t0, double t1) const {
    return gauss_legendre(t0, t1, 4, [this](double t) { return accel(t); });
  }
};

}  // namespace heliest::test

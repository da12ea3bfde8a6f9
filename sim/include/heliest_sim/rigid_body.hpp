// 6-DoF rigid-body state and kinematics in the conventions heliest uses: navigation frame
// north-east-down, body x nose / y right / z down, body->nav rotation C_nb = Rz(psi) Ry(theta) Rx(phi),
// gravity +g along nav z.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "heliest/math/euler.hpp"

namespace heliest_sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Flat state vector: [p_n (3) | v_b (3) | q_nb (w, x, y, z) (4) | omega_b (3)].
inline constexpr int kStateSize = 13;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

struct RigidState {
  Vec3 p_n = Vec3::Zero();        // position, NED (m)
  Vec3 v_b = Vec3::Zero();        // velocity of the CG relative to the (still) air, body axes (m/s)
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> nav
  Vec3 w_b = Vec3::Zero();        // body rates p, q, r (rad/s)

  StateVector to_vector() const;
  static RigidState from_vector(const StateVector& x);
};

// Roll phi, pitch theta, yaw psi (rad): the library's Euler angles (same order and convention);
// angles are wrapped with heliest::wrap_pi, into [-pi, pi).
using Euler = heliest::Euler<double>;

Eigen::Quaterniond quaternion_from_euler(const Euler& e);
Euler euler_from_quaternion(const Eigen::Quaterniond& q);
// Euler-angle rates from body rates (singular at theta = +-90 deg).
Vec3 euler_rates(const Euler& e, const Vec3& w_b);

struct MassProperties {
  double mass = 1.0;                     // kg
  Mat3 inertia = Mat3::Identity();       // kg m^2, body axes about the CG
  Mat3 inertia_inv = Mat3::Identity();   // kept with it: the derivative is evaluated 4000 times/s

  static MassProperties make(double mass, const Mat3& inertia) { return {mass, inertia, inertia.inverse()}; }
};

// Time derivative of the rigid body under a non-gravitational force f_b and moment m_b (body axes,
// about the CG) and uniform gravity g along nav z. The quaternion derivative is 1/2 q (x) [0, w].
StateVector rigid_body_derivative(const StateVector& x, const MassProperties& mp, const Vec3& f_b,
                                  const Vec3& m_b, double gravity);

// Rotational kinetic energy and angular momentum (nav frame), for conservation checks.
double rotational_energy(const RigidState& s, const Mat3& inertia);
Vec3 angular_momentum_nav(const RigidState& s, const Mat3& inertia);

}  // namespace heliest_sim

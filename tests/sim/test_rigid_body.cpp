// Rigid body with the rotor off: a torque-free body conserves angular momentum (nav frame) and
// rotational energy; a force-free body falls with x(t) = x0 + v0 t + g t^2 / 2 (analytic oracles).
#include <gtest/gtest.h>

#include <cmath>

#include "heliest_sim/model.hpp"

namespace heliest_sim {
namespace {

StateVector rk4_free(const MassProperties& mp, const StateVector& x, double dt, double g) {
  auto f = [&](const StateVector& s) { return rigid_body_derivative(s, mp, Vec3::Zero(), Vec3::Zero(), g); };
  const StateVector k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
  StateVector n = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  n.segment<4>(6).normalize();
  return n;
}

TEST(RigidBody, TorqueFreeConservesAngularMomentumAndEnergy) {
  const Model model;  // the A109 inertia, Ixz included
  const MassProperties& mp = model.mass_properties();
  RigidState s;
  s.q_nb = quaternion_from_euler({0.3, -0.2, 1.0});
  s.w_b = Vec3(0.8, -1.5, 0.6);  // tumbling about no principal axis
  const Vec3 h0 = angular_momentum_nav(s, mp.inertia);
  const double e0 = rotational_energy(s, mp.inertia);
  StateVector x = s.to_vector();
  for (int k = 0; k < 20000; ++k) x = rk4_free(mp, x, 1e-3, 0.0);  // 20 s
  const RigidState e = RigidState::from_vector(x);
  EXPECT_LT((angular_momentum_nav(e, mp.inertia) - h0).norm() / h0.norm(), 1e-9);
  EXPECT_LT(std::abs(rotational_energy(e, mp.inertia) - e0) / e0, 1e-9);
  EXPECT_NEAR(e.q_nb.norm(), 1.0, 1e-12);
}

TEST(RigidBody, FreeFallMatchesTheAnalyticParabola) {
  const MassProperties mp = MassProperties::make(2000.0, Vec3(1500, 9000, 8000).asDiagonal());
  RigidState s;
  s.q_nb = quaternion_from_euler({0.1, 0.2, -0.4});
  const Vec3 v0_n(12.0, -3.0, -5.0);
  s.v_b = s.q_nb.toRotationMatrix().transpose() * v0_n;
  s.p_n = Vec3(1, 2, -100);
  StateVector x = s.to_vector();
  const double g = heliest::g0, t = 3.0;
  for (int k = 0; k < 3000; ++k) x = rk4_free(mp, x, 1e-3, g);
  const RigidState e = RigidState::from_vector(x);
  const Vec3 expected = s.p_n + v0_n * t + 0.5 * Vec3(0, 0, g) * t * t;
  EXPECT_LT((e.p_n - expected).norm(), 1e-9);
  EXPECT_LT((e.q_nb.toRotationMatrix() * e.v_b - (v0_n + Vec3(0, 0, g * t))).norm(), 1e-9);
}

TEST(RigidBody, EulerRoundTripAndConvention) {
  const Euler e{0.4, -0.3, 2.0};
  const Euler r = euler_from_quaternion(quaternion_from_euler(e));
  EXPECT_NEAR(r.phi, e.phi, 1e-14);
  EXPECT_NEAR(r.theta, e.theta, 1e-14);
  EXPECT_NEAR(r.psi, e.psi, 1e-14);
  // Pure pitch up by theta: the nose (body x) points up, i.e. negative nav z.
  const Mat3 c = quaternion_from_euler({0, 0.5, 0}).toRotationMatrix();
  EXPECT_NEAR((c * Vec3::UnitX()).z(), -std::sin(0.5), 1e-15);
}

}  // namespace
}  // namespace heliest_sim

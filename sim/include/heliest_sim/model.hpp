// The Heffley-Mnich minimum-complexity helicopter model (NASA CR-177476): forces and moments of
// main rotor, tail rotor, fuselage, horizontal tail and fin, and the state derivative of the 6-DoF
// rigid body they drive. The rotor states (inflow, coning, flapping) are quasi-steady: solved at each
// evaluation, so the model is a pure function of (state, controls).
#pragma once

#include <Eigen/Core>

#include "heliest_sim/a109.hpp"
#include "heliest_sim/rigid_body.hpp"

namespace heliest_sim {

// Controls (rad): [0] collective theta_0, [1] longitudinal cyclic theta_1s (positive aft: tilts the
// disc back), [2] lateral cyclic theta_1c (positive left: tilts the disc left), [3] tail-rotor
// collective theta_0t (positive: tail-rotor thrust to the right, nose left).
using Controls = Eigen::Vector4d;

struct RotorOutput {
  double thrust = 0;     // N
  double inflow = 0;     // induced velocity v_i (m/s), positive through the disc along -thrust
  double a1 = 0, b1 = 0; // main rotor tip-path-plane tilt relative to the shaft: back, right (rad)
  double power = 0;      // W (main rotor: induced + profile + parasite + climb, as the report's torque)
  int iterations = 0;    // inflow Newton iterations
};

struct Loads {
  Vec3 force_b = Vec3::Zero();   // all non-gravitational forces, body axes (N)
  Vec3 moment_b = Vec3::Zero();  // about the CG (N m)
  RotorOutput main_rotor, tail_rotor;
  double power = 0;              // main + tail rotor (W)
};

class Model {
 public:
  explicit Model(const ModelParameters& p = a109(), double gravity = heliest::g0);

  const ModelParameters& parameters() const { return p_; }
  const MassProperties& mass_properties() const { return mp_; }
  double gravity() const { return g_; }

  // True if every control is within its limits (inclusive).
  bool within_limits(const Controls& u) const;
  Controls clamp(const Controls& u) const;

  Loads loads(const StateVector& x, const Controls& u) const;
  // dx/dt; specific_force (if given) receives f_b = F/m = C_bn (a_n - g_n).
  StateVector derivative(const StateVector& x, const Controls& u, Vec3* specific_force = nullptr) const;

 private:
  RotorOutput main_rotor(const Vec3& v_b, const Vec3& w_b, double rho, const Controls& u, Vec3& f_b,
                         Vec3& m_hub_b) const;
  RotorOutput tail_rotor(const Vec3& v_hub_b, double rho, double theta0t) const;

  // Constants of the report's rotor equations, computed once (per unit air density where they
  // scale with it; the density itself varies with altitude).
  struct RotorConstants {
    double omega_r;        // tip speed (m/s)
    double kt_per_rho;     // thrust per (w_b - v_i) per density: Omega R^2 a b c / 4
    double two_area;       // 2 A (momentum balance 2 rho A v_i |V|)
    double profile_per_rho;  // profile power per density, over (Omega^2 R^2 + 4.6 (u^2 + v^2)): Cd0 R b c Omega R / 8
  };
  RotorConstants mr_, tr_;
  double gam_om16_per_rho_;  // Lock number times Omega / 16, with the hinge-offset factor, per density
  double kc_extra_;          // 3/4 Omega e/R (numerator of the hinge-offset part of the coupling K_c)
  double dl_db1_;            // primary flapping stiffness (N m / rad)
  double dl_da1_per_rho_;    // cross flapping stiffness per density
  double ct_rho_;            // C_T rho = W / (A Omega^2 R^2)
  double a_sigma_;           // lift slope times solidity

  ModelParameters p_;
  MassProperties mp_;
  double g_;
};

// Fixed-step classical Runge-Kutta step of the model with controls held over the step; the
// quaternion is renormalised after the step. Returns the new state.
StateVector rk4_step(const Model& m, const StateVector& x, const Controls& u, double dt);

}  // namespace heliest_sim

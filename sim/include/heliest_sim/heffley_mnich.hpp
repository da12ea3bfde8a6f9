// The Heffley-Mnich minimum-complexity helicopter model (NASA CR-177476), the A109's: forces and
// moments of main rotor, tail rotor, fuselage, horizontal tail and fin. The rotor states (inflow,
// coning, flapping) are quasi-steady: solved at each evaluation, so the model is a pure function of
// (state, controls).
#pragma once

#include "heliest/common/constants.hpp"
#include "heliest_sim/a109.hpp"
#include "heliest_sim/loads.hpp"

namespace heliest_sim {

class HeffleyMnichModel {
 public:
  explicit HeffleyMnichModel(const ModelParameters& p = a109(), double gravity = heliest::g0);

  const ModelParameters& parameters() const { return p_; }
  const MassProperties& mass_properties() const { return mp_; }
  double gravity() const { return g_; }
  const ControlLimits& limits() const { return p_.limits; }

  // Trim's start: mid collective, the tail rotor's hover pitch roughly (0.2 and 0.1 rad).
  Controls trim_start() const { return Controls(0.2, 0.0, 0.0, 0.1); }

  Loads loads(const StateVector& x, const Controls& u) const;

 private:
  // Each writes its rotor's output into out (the caller's Loads: no copy of the struct on the way).
  void main_rotor(const Vec3& v_b, const Vec3& w_b, double rho, const Controls& u, Vec3& f_b, Vec3& m_hub_b,
                  RotorOutput& out) const;
  void tail_rotor(const Vec3& v_hub_b, double rho, double theta0t, RotorOutput& out) const;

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

}  // namespace heliest_sim

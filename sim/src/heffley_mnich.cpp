// Heffley-Mnich minimum-complexity model, NASA CR-177476 (1988). The equations are the report's
// main-rotor, tail-rotor, fuselage, horizontal-tail and fin build-up (section "Math model", and its
// program listing), written from their public transcriptions; the names in comments (wr, wb, vhat,
// a_sum, b_sum, KC, ITB, ITB2_OM, DL_DB1, DL_DA1, DB1DV, eps_ht, d_fw) are the report's.
// docs/simulator.md lists each choice where the transcriptions or the report leave one open.
#include "heliest_sim/heffley_mnich.hpp"

#include <algorithm>
#include <cmath>

#include "heliest_sim/atmosphere.hpp"
#include "heliest_sim/inflow.hpp"

namespace heliest_sim {
namespace {

using heliest::pi;

// Air-relative velocity of a point r (body axes, from the CG).
inline Vec3 point_velocity(const Vec3& v_b, const Vec3& w_b, const Vec3& r) {
  return {v_b.x() + (w_b.y() * r.z() - w_b.z() * r.y()), v_b.y() + (w_b.z() * r.x() - w_b.x() * r.z()),
          v_b.z() + (w_b.x() * r.y() - w_b.y() * r.x())};
}

// Surface force with the report's stall limit: linear (ZUU |u| u + ZUW |u| w) in the small-angle
// regime, stalled (ZMAX |V| w, V the total air speed at the surface) beyond |w| > 0.3 |u|.
double surface_force(double rho, const SurfaceParameters& s, double u, double w, double v_total) {
  if (std::abs(w) > 0.3 * std::abs(u)) return 0.5 * rho * s.c_max * v_total * w;
  return 0.5 * rho * (s.c_uu * std::abs(u) * u + s.c_uw * std::abs(u) * w);
}

}  // namespace

HeffleyMnichModel::HeffleyMnichModel(const ModelParameters& p, double gravity) : p_(p), g_(gravity) {
  Mat3 j;
  j << p.ixx, 0, -p.ixz, 0, p.iyy, 0, -p.ixz, 0, p.izz;
  mp_ = MassProperties::make(p.mass, j);
  auto rotor_constants = [](const RotorParameters& r) {
    RotorConstants c{};
    c.omega_r = r.omega * r.radius;
    c.kt_per_rho = r.omega * r.radius * r.radius * r.lift_slope * r.blades * r.chord / 4.0;
    c.two_area = 2.0 * pi * r.radius * r.radius;
    c.profile_per_rho = r.cd0 * r.radius * r.blades * r.chord * c.omega_r / 8.0;
    return c;
  };
  mr_ = rotor_constants(p.main_rotor);
  tr_ = rotor_constants(p.tail_rotor);
  // Flapping constants of the report's tip-path-plane equations (main rotor).
  const RotorParameters& r = p.main_rotor;
  const double e_r = r.hinge_offset / r.radius;
  gam_om16_per_rho_ = r.lift_slope * r.chord * std::pow(r.radius, 4) / r.flap_inertia * r.omega / 16.0 *
                      (1.0 + 8.0 / 3.0 * e_r);
  kc_extra_ = 0.75 * r.omega * e_r;
  dl_db1_ = r.blades / 2.0 * (1.5 * r.flap_inertia * e_r * r.omega * r.omega);
  dl_da1_per_rho_ = 0.5 * r.lift_slope * r.blades * r.chord * r.radius * mr_.omega_r * mr_.omega_r *
                    r.hinge_offset / 6.0;
  ct_rho_ = p.mass * gravity / (pi * r.radius * r.radius * mr_.omega_r * mr_.omega_r);
  a_sigma_ = r.lift_slope * r.blades * r.chord / (pi * r.radius);
}

// Main rotor, as the report: CG velocities (u, v, w) and body rates (p, q); the rate effects enter
// through the flapping. Forces at the hub in body axes, small tip-path-plane angles.
void HeffleyMnichModel::main_rotor(const Vec3& v_b, const Vec3& w_b, double rho, const Controls& c, Vec3& f_b,
                                   Vec3& m_hub_b, RotorOutput& out) const {
  const RotorParameters& r = p_.main_rotor;
  const double u = v_b.x(), v = v_b.y(), w = v_b.z();
  const double p = w_b.x(), q = w_b.y();
  // Controls in the report's swashplate terms: B1S (longitudinal, positive forward) = -theta_1s,
  // A1S (lateral, positive right) = -theta_1c.
  const double th0 = c(0), b1s = -c(1), a1s = -c(2);

  // Tip-path-plane flapping, quasi-steady: the report's first-order TPP equations
  //   a1_dot = -ITB b_sum - ITB2_OM a_sum - q,   b1_dot = -ITB a_sum + ITB2_OM b_sum - p,
  //   a_sum = b1 - A1S + KC a1 + DB1DV v (1 + W),  b_sum = a1 + B1S - KC b1 + DA1DU u (1 + 2 W),
  // with the rates set to zero (the TPP time constant, 1/ITB ~ 0.06 s, is below the rigid-body modes).
  // W is the report's low-speed wake factor: 1 while the body-x airspeed u is below VTRANS (50 ft/s;
  // signed, so rearward flight has it too), else 0 -- a step, as in the report.
  const double gam_om16 = rho * gam_om16_per_rho_;
  const double kc = kc_extra_ / gam_om16 + r.k1;                          // flapping aero coupling
  const double om_gam = r.omega / gam_om16;
  const double itb2_om = r.omega / (1.0 + om_gam * om_gam);                  // cross coupling (1/s)
  const double itb = itb2_om * r.omega / gam_om16;                           // primary response (1/s)
  const double ct = ct_rho_ / rho;
  const double db1dv = 2.0 / mr_.omega_r * (8.0 * ct / a_sigma_ + std::sqrt(ct / 2.0));  // TPP dihedral
  const double da1du = -db1dv;                                                           // flap-back
  const double den = itb * itb + itb2_om * itb2_om;
  const double a_sum = -(itb2_om * q + itb * p) / den;
  const double b_sum = (itb2_om * p - itb * q) / den;
  // a1 - KC b1 = b_sum - B1S - DA1DU u (1 + 2 W),   KC a1 + b1 = a_sum + A1S - DB1DV v (1 + W).
  const double wake = u < p_.wake_transition_speed ? 1.0 : 0.0;
  const double ra = b_sum - b1s - da1du * u * (1.0 + 2.0 * wake), rb = a_sum + a1s - db1dv * v * (1.0 + wake);
  const double a1 = (ra + kc * rb) / (1.0 + kc * kc);
  const double b1 = (rb - kc * ra) / (1.0 + kc * kc);

  // Thrust and inflow: wr = w + (a1 - i_s) u - b1 v (velocity normal to the tip-path plane),
  // wb = wr + 2/3 Omega R (theta_0 + 3/4 theta_t), T = (wb - vi) rho Omega R^2 a b c / 4, with vi from
  // the momentum balance the report iterates (vhat^2 = u^2 + v^2 + wr (wr - 2 vi),
  // vi^2 = sqrt((vhat^2/2)^2 + (T / (2 rho A))^2) - vhat^2/2), solved here in closed form by Newton.
  const double wr = w + (a1 - p_.shaft_tilt) * u - b1 * v;
  const double wb = wr + 2.0 / 3.0 * mr_.omega_r * (th0 + 0.75 * r.twist);
  const double kt = rho * mr_.kt_per_rho;
  const double u2 = u * u + v * v;
  const InflowSolution s = solve_inflow(rho * mr_.two_area, u2, kt, wb, wr);

  out.inflow = s.v;
  out.iterations = s.iterations;
  out.a1 = a1;
  out.b1 = b1;
  out.thrust = kt * (wb - s.v);
  // X = -T (a1 - i_s), Y = T b1, Z = -T; hub moments: primary stiffness DL_DB1 on (b1, a1) and the
  // cross stiffness DL_DA1 on the blade pitch seen by the tip-path plane (a1 + B1S - K1 b1,
  // -b1 + A1S - K1 a1).
  f_b = Vec3(-out.thrust * (a1 - p_.shaft_tilt), out.thrust * b1, -out.thrust);
  const double dl_da1 = rho * dl_da1_per_rho_;
  m_hub_b = Vec3(dl_db1_ * b1 + dl_da1 * (a1 + b1s - r.k1 * b1), dl_db1_ * a1 + dl_da1 * (-b1 + a1s - r.k1 * a1),
                 0.0);
  // Induced + profile power; the parasite and climb terms are added in loads().
  out.power = out.thrust * s.v + rho * mr_.profile_per_rho * (mr_.omega_r * mr_.omega_r + 4.6 * u2);
}

// Tail rotor: the report's thrust/inflow with vr = -(v - r D + p H) normal to the disc (thrust along +y),
// vhat^2 = (w + q D)^2 + u^2 + vr (vr - 2 vi); here from the hub's air velocity, which is that.
void HeffleyMnichModel::tail_rotor(const Vec3& v_hub_b, double rho, double theta0t, RotorOutput& out) const {
  const double vr = -v_hub_b.y();
  const double kt = rho * tr_.kt_per_rho;
  // theta0t is the root pitch, as the report writes the tail rotor: vb = vr + 2/3 Omega R (theta_0t +
  // 3/4 theta_tw). (The trim table is compared as the tip pitch theta_0t + theta_tw: docs/simulator.md.)
  const double vb = vr + 2.0 / 3.0 * tr_.omega_r * (theta0t + 0.75 * p_.tail_rotor.twist);
  const double u2 = v_hub_b.x() * v_hub_b.x() + v_hub_b.z() * v_hub_b.z();
  const InflowSolution s = solve_inflow(rho * tr_.two_area, u2, kt, vb, vr);
  out.inflow = s.v;
  out.iterations = s.iterations;
  out.thrust = kt * (vb - s.v);
  out.power = out.thrust * s.v;  // the report's tail-rotor power: induced only
}

Loads HeffleyMnichModel::loads(const StateVector& x, const Controls& u) const {
  const Vec3 v_b = x.segment<3>(3);
  const Vec3 w_b = x.segment<3>(10);
  const double rho = isa_density(-x(2));
  Loads l;

  const Vec3 r_mr(p_.main_rotor.x, p_.main_rotor.y, p_.main_rotor.z);
  Vec3 f_mr, m_mr;
  main_rotor(v_b, w_b, rho, u, f_mr, m_mr, l.main_rotor);
  l.force_b += f_mr;
  l.moment_b += m_mr + r_mr.cross(f_mr);
  const double vi = l.main_rotor.inflow;

  const Vec3 r_tr(p_.tail_rotor.x, p_.tail_rotor.y, p_.tail_rotor.z);
  tail_rotor(point_velocity(v_b, w_b, r_tr), rho, u(3), l.tail_rotor);
  const Vec3 f_tr(0.0, l.tail_rotor.thrust, 0.0);
  l.force_b += f_tr;
  l.moment_b += r_tr.cross(f_tr);

  // Fuselage: drag areas with the CG velocities, its vertical velocity in the main-rotor wash
  // (wa = w - vi). The vertical force acts at the report's wash position d_fw, aft of the hub by the
  // wake skew u / (vi - w) times the hub height above the centre of pressure:
  // M = Z d_fw - X H_fus, L = Y H_fus.
  const double uf = v_b.x(), vf = v_b.y(), wf = v_b.z() - vi;
  const double x_fus = 0.5 * rho * p_.fus_xuu * std::abs(uf) * uf;
  const double y_fus = 0.5 * rho * p_.fus_yvv * std::abs(vf) * vf;
  const double z_fus = 0.5 * rho * p_.fus_zww * std::abs(wf) * wf;
  const double h_mr = -p_.main_rotor.z, d_mr = -p_.main_rotor.x;  // report's H (up), D (aft) from the CG
  const double h_fus = -p_.fus_z, d_fus = -p_.fus_x;
  // The skew term is x_fus-free: Z d_fw = Z (u / -wa) (H_mr - H_fus) - Z (D_fus - D_mr), and
  // Z / -wa = -rho/2 ZWW |wa| stays finite as wa -> 0.
  const double z_skew = -0.5 * rho * p_.fus_zww * std::abs(wf) * uf * (h_mr - h_fus);
  l.force_b += Vec3(x_fus, y_fus, z_fus);
  l.moment_b += Vec3(y_fus * h_fus, z_skew - z_fus * (d_fus - d_mr) - x_fus * h_fus, 0.0);
  const double p_parasite = -(x_fus * uf + y_fus * vf + z_fus * wf);

  // Horizontal tail in the main-rotor wash: the report's triangular downwash, eps_ht = 2 (1 - d/R)
  // for 0 < d < R, with d = u / (vi - w) (H_mr - H_ht) - (D_ht - D_mr - R) the tail's distance into
  // the skewed wake; wa = w - eps_ht vi + D_ht q.
  const SurfaceParameters& ht = p_.horizontal_tail;
  const double h_ht = -ht.z, d_ht = -ht.x, radius = p_.main_rotor.radius;
  const double wash_den = vi - v_b.z();
  double eps_ht = 0.0;
  if (wash_den > 0.0) {
    const double d_dw = v_b.x() / wash_den * (h_mr - h_ht) - (d_ht - d_mr - radius);
    if (d_dw > 0.0 && d_dw < radius) eps_ht = 2.0 * (1.0 - d_dw / radius);
  }
  const double wa_ht = v_b.z() - eps_ht * vi + d_ht * w_b.y();
  const double vta_ht = std::sqrt(v_b.x() * v_b.x() + v_b.y() * v_b.y() + wa_ht * wa_ht);
  const Vec3 r_ht(ht.x, ht.y, ht.z);
  const Vec3 f_ht(0.0, 0.0, surface_force(rho, ht, v_b.x(), wa_ht, vta_ht));
  l.force_b += f_ht;
  l.moment_b += r_ht.cross(f_ht);

  // Fin in the tail rotor's inflow: va = v + vi_tr - D_vt r (+ p H_vt).
  const SurfaceParameters& vt = p_.fin;
  const Vec3 r_vt(vt.x, vt.y, vt.z);
  const Vec3 vv = point_velocity(v_b, w_b, r_vt);
  const double va_vt = vv.y() + l.tail_rotor.inflow;
  const double vta_vt = std::sqrt(v_b.x() * v_b.x() + va_vt * va_vt);
  const Vec3 f_vt(0.0, surface_force(rho, vt, v_b.x(), va_vt, vta_vt), 0.0);
  l.force_b += f_vt;
  l.moment_b += r_vt.cross(f_vt);

  // Main-rotor torque: the report's total rotor power (induced + profile + fuselage parasite + climb
  // W hdot) over Omega, reacting nose right about body z (counter-clockwise rotor seen from above).
  const double qw = x(6), qx = x(7), qy = x(8), qz = x(9);
  const double down_rate = 2.0 * (qx * qz - qw * qy) * v_b.x() + 2.0 * (qy * qz + qw * qx) * v_b.y() +
                           (1.0 - 2.0 * (qx * qx + qy * qy)) * v_b.z();
  l.main_rotor.power += p_parasite - mp_.mass * g_ * down_rate;
  l.moment_b.z() += l.main_rotor.power / p_.main_rotor.omega;

  l.power = l.main_rotor.power + l.tail_rotor.power;
  return l;
}

}  // namespace heliest_sim

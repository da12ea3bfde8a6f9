// The X-Cell 60 (Gavrilets, Mettler and Feron) against its publication: the hover's thrust and
// inflow against the report's momentum and blade-element pair solved in closed form, the pitch of
// fast forward flight against the attitude the report identified the fuselage drag from, the hover
// derivatives against the report's hub-moment law and tau_e (Eq. 23) and the tail rotor's thrust
// slope against Eq. 9; and the scenario flown with it.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include "heliest_sim/atmosphere.hpp"
#include "heliest_sim/cli.hpp"
#include "heliest_sim/linearise.hpp"
#include "heliest_sim/monte_carlo.hpp"
#include "heliest_sim/scenario.hpp"
#include "heliest_sim/trim.hpp"

namespace heliest_sim {
namespace {

using heliest::pi;

const XCell60Parameters kP = xcell60();
constexpr double kRho = 1.225;  // ISA sea level, where the trims are flown

double sigma() { return kP.blades * kP.chord / (pi * kP.radius); }
double tip_speed() { return kP.omega_nom * kP.radius; }
double disc_area() { return pi * kP.radius * kP.radius; }

// The report's hover pair at mu = mu_z = 0 for a collective theta_0 (section 4.1.1):
// C_T = a sigma / 2 (theta_0 / 3 - lambda_0 / 2) and C_T = 2 eta_w lambda_0^2, i.e. the quadratic
// 2 eta_w lambda^2 + a sigma / 4 lambda - a sigma theta_0 / 6 = 0.
struct Hover {
  double lambda0, ct;
};
Hover hover_pair(double theta0) {
  const double as = kP.lift_slope * sigma(), eta = kP.wake_efficiency;
  const double a = 2 * eta, b = as / 4, c = -as * theta0 / 6;
  const double lambda = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  return {lambda, 2 * eta * lambda * lambda};
}

TrimResult trim_at(const Model& m, double speed) {
  TrimRequest req;
  req.speed = speed;
  return trim(m, req);
}

// The hover trim, its linearisation, and the report's rotor constants there: the hub's stiffness
// K_beta + T h_mr (N m/rad, T from the closed-form pair) and tau_e = 16 / (gamma_fb Omega) (Eq. 23).
struct HoverPoint {
  TrimResult trim;
  Linearisation lin;
  Hover pair;
  double stiffness, tau_e;
};
HoverPoint hover_point(const Model& m) {
  HoverPoint h;
  h.trim = trim_at(m, 0.0);
  h.lin = linearise(m, h.trim);
  h.pair = hover_pair(h.trim.controls(0));
  h.stiffness = kP.hub_stiffness + h.pair.ct * kRho * disc_area() * tip_speed() * tip_speed() * kP.h_mr;
  h.tau_e = 16.0 / (kP.flybar_lock * kP.omega_nom);
  return h;
}

TEST(XCell60, HoverThrustAndInflowAreTheReportsPairInClosedForm) {
  const Model m(kP);
  const TrimResult r = trim_at(m, 0.0);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_DOUBLE_EQ(isa_density(0.0), kRho);
  const Hover h = hover_pair(r.controls(0));
  const double scale = kRho * disc_area() * tip_speed() * tip_speed();
  // The closed form against the model's Newton solve: rounding only.
  EXPECT_NEAR(r.loads.main_rotor.thrust, h.ct * scale, 1e-9 * h.ct * scale);
  EXPECT_NEAR(r.loads.main_rotor.inflow, h.lambda0 * tip_speed(), 1e-9 * tip_speed());
  // Along the shaft the thrust carries the weight's component m g cos(phi) cos(theta) and the
  // fuselage's download in the wash, rho/2 S_z v_i^2 (section 4.3; the stabiliser sees no wake in
  // hover): to the trim's residual (1e-9 m/s^2).
  const double w = kP.mass * m.gravity();
  const double vi = r.loads.main_rotor.inflow;
  const double download = 0.5 * kRho * kP.s_z * vi * vi;
  const double along_shaft = w * std::cos(r.attitude.phi) * std::cos(r.attitude.theta);
  EXPECT_NEAR(r.loads.main_rotor.thrust, along_shaft + download, 1e-8 * w);
  // The hover's thrust coefficient is well inside the clip C_T,max, and the power inside the engine's
  // 2000 W (Table 1).
  EXPECT_LT(h.ct, kP.ct_max);
  EXPECT_LT(r.loads.power, 2000.0);
  std::printf("X-Cell hover: collective %.4f rad, C_T %.5f, v_i %.3f m/s, power %.0f W, phi %.2f deg, "
              "theta %.2f deg, tail %.4f rad\n",
              r.controls(0), h.ct, vi, r.loads.power, r.attitude.phi / heliest::deg,
              r.attitude.theta / heliest::deg, r.controls(3));
}

// Section 4.3: the fuselage's frontal drag area S_x was found from the pitch attitude of -10 deg at
// 14.5 m/s forward flight, with the balance tan(theta) = rho/2 S_x V^2 / (m g); the table gives it to
// one significant figure, 0.1 m^2 (the -10 deg needs 0.11 m^2). The model's oracle is that balance
// with 0.1 m^2 plus what the model adds to it in closed form: the horizontal stabiliser in the full
// wake (K_lambda = 1.5 at this speed, w_ht = w - 1.5 V_imr, V_imr = T / (2 rho A eta_w V) in fast
// flight) pitches the nose up by Z_ht l_ht, which the disc cancels by tilting forward by
// Z_ht l_ht / (K_beta + T h_mr); to 0.3 deg, the fuselage's drag on the velocity with the wash
// (2.7 % more drag: 0.25 deg). The published -10 deg is then 1.4 deg away (bound 1.6): the rounding
// of S_x (0.9 deg) and the stabiliser (0.7 deg), docs/simulator-trim-findings.md.
TEST(XCell60, FastForwardFlightPitchIsTheOneTheDragWasIdentifiedFrom) {
  const Model m(kP);
  const double speed = 14.5;
  const TrimResult r = trim_at(m, speed);
  ASSERT_TRUE(r.ok) << r.message;
  const double w = kP.mass * m.gravity();
  const double balance = -std::atan(0.5 * kRho * kP.s_x * speed * speed / w);
  const double thrust = w / std::cos(balance);
  const double v_imr = thrust / (2 * kRho * disc_area() * kP.wake_efficiency * speed);
  const double w_ht = speed * std::sin(balance) - 1.5 * v_imr;
  const double z_ht =
      -0.5 * kRho * kP.s_ht * (kP.cla_ht * speed * std::cos(balance) + std::abs(w_ht)) * w_ht;
  const double tilt = z_ht * kP.l_ht / (kP.hub_stiffness + thrust * kP.h_mr);
  const double expected = balance + tilt;
  const double theta = r.attitude.theta;
  std::printf("X-Cell at %.1f m/s: theta %.2f deg (balance with S_x = 0.1: %.2f deg, with the stabiliser "
              "%.2f deg; published -10 deg), collective %.4f, cyclics %.4f %.4f, tail %.4f rad\n",
              speed, theta / heliest::deg, balance / heliest::deg, expected / heliest::deg, r.controls(0),
              r.controls(1), r.controls(2), r.controls(3));
  EXPECT_NEAR(theta, expected, 0.3 * heliest::deg);
  EXPECT_NEAR(theta, -10.0 * heliest::deg, 1.6 * heliest::deg);
}

// The hover derivatives the report's rotor gives in closed form: the hub moments are
// (K_beta + T h_mr) times the flapping (a1, b1), the flapping's steady state is a1 = -tau_e q +
// da1/dmu u / (Omega R) + A_lon delta_lon (Eqs. 25-26) with tau_e = 16 / (gamma_fb Omega) (Eq. 23) and
// da1/dmu = 2 K_mu (4/3 delta_col - lambda_0). In hover nothing else moves these: the fuselage acts at
// the CG, the stabiliser's and the tail rotor's forces are quadratic in u and q there. The finite
// differences (step 1e-5) are good to 1e-6; the bound is 1e-5 relative.
TEST(XCell60, HoverDerivativesAreTheReportsHubMomentLaw) {
  const HoverPoint hp = hover_point(Model(kP));
  ASSERT_TRUE(hp.trim.ok) << hp.trim.message;
  const TrimResult& r = hp.trim;
  const Linearisation& lin = hp.lin;
  const Hover& h = hp.pair;
  const double stiffness = hp.stiffness, tau_e = hp.tau_e;
  using L = Linearisation;
  const double m_q = -stiffness * tau_e / kP.iyy;
  const double m_lon = stiffness * kP.a_lon / kP.iyy;
  const double l_lat = -stiffness * kP.b_lat / kP.ixx;  // the control is positive left
  const double m_u = stiffness * 2 * kP.k_mu * (4.0 / 3.0 * r.controls(0) - h.lambda0) / tip_speed() / kP.iyy;
  EXPECT_NEAR(lin.a(L::kQ, L::kQ), m_q, 1e-5 * std::abs(m_q));
  EXPECT_NEAR(lin.b(L::kQ, 1), m_lon, 1e-5 * std::abs(m_lon));
  EXPECT_NEAR(lin.b(L::kP, 2), l_lat, 1e-5 * std::abs(l_lat));
  EXPECT_NEAR(lin.a(L::kQ, L::kU), m_u, 1e-5 * std::abs(m_u));
  // The spring is most of the control moment (the report's point: 54 of 73 N m/rad).
  EXPECT_GT(kP.hub_stiffness / stiffness, 0.7);
  std::printf("X-Cell hover: K_beta + T h_mr = %.2f N m/rad, tau_e %.4f s, M_q %.3f /s, M_lon %.1f, L_lat %.1f "
              "/s^2, M_u %.4f\n",
              stiffness, tau_e, m_q, m_lon, l_lat, m_u);
}

// Eq. 9: at hover the thrust coefficient's slope with collective is 8/3 a sigma lambda_0 /
// (16 lambda_0 + a sigma), lambda_0 = sqrt(C_T / 2) (eta = 1 for the tail rotor). The model solves
// the nonlinear pair; its central difference must be that slope (to 1e-6 relative: the difference's
// truncation, step 1e-5 rad). At the hover trim the tail sees no main-rotor wake (K_lambda = 0) and
// no in-plane flow, so mu = 0 as Eq. 9 assumes.
TEST(XCell60, TailRotorThrustSlopeIsEquationNine) {
  const Model m(kP);
  const TrimResult r = trim_at(m, 0.0);
  ASSERT_TRUE(r.ok) << r.message;
  const double omega_r = kP.omega_nom * kP.tr_gear * kP.tr_radius;
  const double scale = kRho * pi * kP.tr_radius * kP.tr_radius * omega_r * omega_r;
  const double ct = r.loads.tail_rotor.thrust / scale;
  const double lambda0 = std::sqrt(std::abs(ct) / 2);
  const double as = kP.tr_lift_slope * kP.tr_blades * kP.tr_chord / (pi * kP.tr_radius);
  const double slope = 8.0 / 3.0 * as * lambda0 / (16 * lambda0 + as) * scale;  // N/rad
  const double d = 1e-5;
  Controls up = r.controls, um = r.controls;
  up(3) += d;
  um(3) -= d;
  const double model = (m.loads(r.state, up).tail_rotor.thrust - m.loads(r.state, um).tail_rotor.thrust) / (2 * d);
  EXPECT_NEAR(model, slope, 1e-6 * slope);
  // The trim's tail thrust to the left (-y) holds the clockwise rotor's torque.
  EXPECT_LT(r.loads.tail_rotor.thrust, 0.0);
}

// The paper's scenario flown with the X-Cell by the same controller (truth feedback), with its steps
// halved and more (theta 10 deg, phi -10 deg): at the paper's 20 / -30 deg the X-Cell is 10 m/s
// sideways at 2.8 s, where its tail rotor needs more than its 0.38 rad of pitch to hold the heading
// (docs/simulator.md). The attitude and height settle on the commands to 0.2 deg and 1 cm.
TEST(XCell60, FliesThePapersStepsWithinItsTailRotorsAuthority) {
  const Model m(kP);
  ScenarioConfig c;
  c.theta_cmd = kXCell60ThetaCmd;  // the steps the verification flies (monte_carlo.hpp)
  c.phi_cmd = kXCell60PhiCmd;
  const RunSummary s = ScenarioRunner(m, c).run();
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_LT(s.max_steady_error(0), 0.2 * heliest::deg);
  EXPECT_LT(s.max_steady_error(1), 0.2 * heliest::deg);
  EXPECT_LT(s.max_steady_error(2), 0.2 * heliest::deg);
  EXPECT_LT(s.max_steady_error(3), 0.01);
  EXPECT_GT(s.max_speed, 5.0);  // it flew somewhere
}

// The quasi-steady flapping against the report's first-order flapping (Eqs. 25-26 with their rates):
// in hover the report's roll axis is tau_e b1_dot = -b1 - tau_e p + B_lat delta_lat with
// Ixx p_dot = (K_beta + T h_mr) b1, i.e. p / delta = S B / (Ixx (tau_e s^2 + s) + S tau_e) (S the
// stiffness), whose roll-flap mode is at sqrt(S / Ixx) = 20 rad/s (damping 0.21); the model's
// steady flapping turns that into the subsidence p / delta = L_delta / (s - L_p). Below the
// controller's 3 rad/s the two agree to 3 % in gain and 0.5 deg in phase (the model's L_p has the
// fin and tail rotor besides); at 5 rad/s the gap is 6 %, at 10 rad/s 23 %: docs/simulator.md.
TEST(XCell60, QuasiSteadyFlappingIsTheReportsFlappingBelowThreeRadPerSecond) {
  const HoverPoint hp = hover_point(Model(kP));
  ASSERT_TRUE(hp.trim.ok) << hp.trim.message;
  const double stiffness = hp.stiffness, tau_e = hp.tau_e;
  using L = Linearisation;
  const Linearisation& lin = hp.lin;
  const double l_p = lin.a(L::kP, L::kP), l_delta = -lin.b(L::kP, 2);  // per rad of right cyclic
  for (double w : {0.5, 1.0, 2.0, 3.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> report = stiffness * kP.b_lat / (kP.ixx * (tau_e * s * s + s) + stiffness * tau_e);
    const std::complex<double> model = l_delta / (s - l_p);
    EXPECT_NEAR(std::abs(model) / std::abs(report), 1.0, 0.03) << w << " rad/s";
    EXPECT_NEAR(std::arg(model / report), 0.0, 0.5 * heliest::deg) << w << " rad/s";
  }
}

// heliest-sim --helicopter picks the model (and a scenario file's "helicopter = ..." line).
TEST(XCell60, HeliestSimTakesEitherHelicopter) {
  CliOptions o;
  std::string err;
  ASSERT_TRUE(parse_cli({"--helicopter", "xcell60"}, o, err)) << err;
  EXPECT_EQ(o.helicopter, Helicopter::kXCell60);
  EXPECT_EQ(Model::of(o.helicopter).helicopter(), Helicopter::kXCell60);
  EXPECT_EQ(Model::of(Helicopter::kA109).helicopter(), Helicopter::kA109);
  EXPECT_EQ(Model().helicopter(), Helicopter::kA109);  // the default
  EXPECT_DOUBLE_EQ(Model::of(o.helicopter).mass_properties().mass, kP.mass);
  CliOptions bad;
  EXPECT_FALSE(parse_cli({"--helicopter", "r50"}, bad, err));
  EXPECT_NE(err.find("--helicopter"), std::string::npos) << err;
}

}  // namespace
}  // namespace heliest_sim

// Guidance (long flights): the reference route is self-consistent (its position is the integral of
// its velocity, by quadrature; its velocity the integral of its acceleration; a square of four legs
// closes), and the closed loop with the outer loop flies it: it holds position while hovering and
// cruises at the commanded speed, with truth fed back. The manoeuvres (a coordinated turn, a dash with
// a quick stop): the same self-consistency by quadrature and differences, the turn's acceleration that
// of its bank, and the A109 flying them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "heliest_sim/guidance.hpp"
#include "heliest_sim/scenario.hpp"

using namespace heliest_sim;

namespace {

GuidanceConfig legs(double hover, double cruise, double speed) {
  GuidanceConfig g;
  g.enabled = true;
  g.hover_leg = hover;
  g.cruise_leg = cruise;
  g.cruise_speed = speed;
  return g;
}

TEST(Guidance, RoutePositionIsTheIntegralOfItsVelocity) {
  const GuidanceConfig g = legs(30, 60, 8);
  const double h = 1e-3, cycle = g.hover_leg + g.cruise_leg;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  // Trapezoidal quadrature of v (and of a) over two squares of legs.
  RoutePoint prev = route_at(g, 0.0);
  for (double t = h; t <= 8 * cycle + 1e-9; t += h) {
    const RoutePoint now = route_at(g, t);
    p += 0.5 * h * (prev.v + now.v);
    v += 0.5 * h * (prev.a + now.a);
    prev = now;
    if (std::fmod(t + 1e-9, 17.0) < h) {  // spot checks along the way
      ASSERT_LT((p - now.p).norm(), 1e-3) << "t = " << t;
      ASSERT_LT((v - now.v).norm(), 2e-3) << "t = " << t;
    }
  }
  // Four legs close the square: back at the origin, at rest, heading north again (mod 2 pi).
  const RoutePoint end = route_at(g, 8 * cycle);
  EXPECT_LT(end.p.norm(), 1e-6);
  EXPECT_LT(end.v.norm(), 1e-9);
  EXPECT_NEAR(route_at(g, 4 * cycle + g.hover_leg).psi, 0.0, 1e-9);
  // Cruise legs reach the commanded speed along their course: north, east, south, west.
  const double mid = g.hover_leg + 0.5 * g.cruise_leg;
  EXPECT_NEAR(route_at(g, mid).v.x(), 8.0, 1e-12);
  EXPECT_NEAR(route_at(g, cycle + mid).v.y(), 8.0, 1e-12);
  EXPECT_NEAR(route_at(g, 2 * cycle + mid).v.x(), -8.0, 1e-12);
  EXPECT_NEAR(route_at(g, 3 * cycle + mid).v.y(), -8.0, 1e-12);
  EXPECT_NEAR(route_at(g, cycle + mid).psi, heliest::pi / 2, 1e-12);
}

TEST(Guidance, RefusesLegsTooShortToStop) {
  GuidanceConfig g = legs(30, 10, 10);  // 10 m/s at 0.5 m/s^2 needs 40 s to speed up and stop
  EXPECT_NE(validate(g).find("too short"), std::string::npos);
  g.enabled = false;
  EXPECT_TRUE(validate(g).empty());
}

TEST(Guidance, ClosedLoopHoldsPositionAndCruises) {
  ScenarioConfig c;
  c.guidance = legs(60, 120, 10);
  c.duration = 175;  // the hover leg, then the cruise leg until it slows down
  c.log_rate = 10;
  const Model m;
  ScenarioRunner r(m, c);
  double worst_hover = 0, worst_cruise = 0;
  r.on_record([&](const StepRecord& s) {
    const RoutePoint rp = route_at(c.guidance, s.t);
    if (s.t > 10 && s.t < 60) worst_hover = std::max(worst_hover, (s.truth.p_n - rp.p).head<2>().norm());
    if (s.t > 110 && s.t < 150) worst_cruise = std::max(worst_cruise, std::abs(s.v_n.x() - 10.0));
  });
  const RunSummary sum = r.run();
  ASSERT_TRUE(sum.ok) << sum.message;
  EXPECT_LT(worst_hover, 0.5);   // m from the hover point
  EXPECT_LT(worst_cruise, 0.5);  // m/s from the cruise speed, after the ramp
  std::printf("worst hover position error %.3f m, worst cruise speed error %.3f m/s\n", worst_hover, worst_cruise);
}

GuidanceConfig manoeuvre(Route route) {
  GuidanceConfig g;
  g.enabled = true;
  g.route = route;
  g.hover_leg = 10, g.cruise_speed = 20, g.acceleration = 1.0, g.cruise_leg = 20;
  g.max_tilt = 40 * heliest::deg;
  return g;
}

// Position against the trapezoid integral of the velocity and velocity against that of the
// acceleration, 1 ms steps over the route (the turn's roll-in and circle, the dash's stop).
TEST(Guidance, ManoeuvresAreIntegralsOfTheirVelocityAndAcceleration) {
  for (const Route route : {Route::kTurn, Route::kDash}) {
    const GuidanceConfig g = manoeuvre(route);
    const double h = 1e-3;
    RoutePoint prev = route_at(g, 0.0);
    Vec3 p = prev.p, v = prev.v;
    double worst_p = 0, worst_v = 0, worst_psi = 0;
    for (double t = h; t <= 90.0; t += h) {
      const RoutePoint now = route_at(g, t);
      p += 0.5 * h * (prev.v + now.v), v += 0.5 * h * (prev.a + now.a);
      worst_p = std::max(worst_p, (p - now.p).norm());
      worst_v = std::max(worst_v, (v - now.v).norm());
      worst_psi = std::max(worst_psi, std::abs(heliest::wrap_pi(now.psi - prev.psi - 0.5 * h * (prev.psi_d + now.psi_d))));
      prev = now;
    }
    EXPECT_LT(worst_p, 2e-3) << int(route);  // the trapezoid's own error over 90 s (the steps in a)
    EXPECT_LT(worst_v, 2e-3) << int(route);
    EXPECT_LT(worst_psi, 1e-7) << int(route);
  }
}

TEST(Guidance, TheTurnIsCoordinatedAtItsBank) {
  const GuidanceConfig g = manoeuvre(Route::kTurn);
  const double R = 20.0 * 20.0 / (heliest::g0 * std::tan(g.bank));
  for (double t = 45; t < 90; t += 1.7) {
    const RoutePoint r = route_at(g, t);
    // Level flight: the acceleration is horizontal, at right angles to the velocity, of g tan(bank);
    // the heading is the course; the turn rate V / R.
    EXPECT_NEAR(r.a.norm(), heliest::g0 * std::tan(g.bank), 1e-9);
    EXPECT_NEAR(r.a.dot(r.v), 0.0, 1e-9);
    EXPECT_NEAR(r.v.norm(), 20.0, 1e-12);
    EXPECT_NEAR(heliest::wrap_pi(r.psi - std::atan2(r.v.y(), r.v.x())), 0.0, 1e-12);
    EXPECT_NEAR(r.psi_d, 20.0 / R, 1e-12);
  }
  GuidanceConfig flat = g;
  flat.bank = 45 * heliest::deg;  // at or above the tilt limit: refused
  flat.max_tilt = 45 * heliest::deg;
  EXPECT_NE(validate(flat).find("bank"), std::string::npos);
}

// The A109 flies them with truth fed back: the turn at its bank, and the dash's stop.
TEST(Guidance, ClosedLoopFliesTheTurnAndTheDash) {
  for (const Route route : {Route::kTurn, Route::kDash}) {
    ScenarioConfig c;
    c.guidance = manoeuvre(route);
    c.duration = route == Route::kTurn ? 70 : 75;
    c.log_rate = 10;
    const Model m;
    ScenarioRunner r(m, c);
    double worst_bank = 0, worst_speed = 0, worst_stop = 0, speed_after_stop = 0, peak_pitch = 0;
    r.on_record([&](const StepRecord& s) {
      const RoutePoint rp = route_at(c.guidance, s.t);
      if (route == Route::kTurn && s.t > 50) {
        worst_bank = std::max(worst_bank, std::abs(s.attitude.phi - c.guidance.bank));
        worst_speed = std::max(worst_speed, std::abs(s.v_n.head<2>().norm() - 20.0));
      }
      if (route == Route::kDash && s.t > 68) worst_stop = std::max(worst_stop, (s.truth.p_n - rp.p).head<2>().norm());
      if (route == Route::kDash && s.t > 45 && s.t < 60) peak_pitch = std::max(peak_pitch, s.attitude.theta);
      if (route == Route::kDash && std::abs(s.t - 60.0) < 1e-6) speed_after_stop = s.v_n.norm();
    });
    const RunSummary sum = r.run();
    ASSERT_TRUE(sum.ok) << sum.message;
    if (route == Route::kTurn) {
      std::printf("turn: bank off 30 deg by up to %.2f deg, speed off 20 m/s by up to %.2f m/s\n",
                  worst_bank / heliest::deg, worst_speed);
      EXPECT_LT(worst_bank, 3 * heliest::deg);
      EXPECT_LT(worst_speed, 1.0);
    } else {
      // 20 m/s to rest at 4 m/s^2 (5 s, from 50 s): nose up by about atan(4 / g) = 22 deg past trim,
      // below 1 m/s 5 s after, back on the stop point on the position loop's 10 s time constant.
      std::printf("dash: peak pitch %.1f deg, speed 5 s after the stop %.2f m/s, %.2f m from the stop point after 68 s\n",
                  peak_pitch / heliest::deg, speed_after_stop, worst_stop);
      EXPECT_GT(peak_pitch, 15 * heliest::deg);
      EXPECT_LT(speed_after_stop, 1.0);
      EXPECT_LT(worst_stop, 3.0);
    }
  }
}

}  // namespace

// Guidance (long flights): the reference route is self-consistent (its position is the integral of
// its velocity, by quadrature; its velocity the integral of its acceleration; a square of four legs
// closes), and the closed loop with the outer loop flies it: it holds position while hovering and
// cruises at the commanded speed, with truth fed back.
#include <gtest/gtest.h>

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

}  // namespace

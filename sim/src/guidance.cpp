#include "heliest_sim/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace heliest_sim {
namespace {

using heliest::pi;
constexpr double kGravity = heliest::g0;

// Distance, speed and acceleration tau seconds into a cruise leg of length T: a trapezoid in speed
// (ramp up at a to V, hold, ramp down to rest at T).
void trapezoid(double tau, double T, double V, double a, double& d, double& v, double& acc) {
  const double tr = V / a;  // ramp time (validate() keeps 2 tr <= T)
  if (tau <= tr) {
    v = a * tau, acc = a, d = 0.5 * a * tau * tau;
  } else if (tau <= T - tr) {
    v = V, acc = 0, d = 0.5 * V * tr + V * (tau - tr);
  } else {
    const double left = T - tau;
    v = a * left, acc = -a, d = V * (T - tr) - 0.5 * a * left * left;
  }
}

}  // namespace

std::string validate(const GuidanceConfig& g) {
  std::ostringstream e;
  if (!g.enabled) return {};
  const std::pair<const char*, double> positive[] = {{"hover-leg", g.hover_leg}, {"cruise-leg", g.cruise_leg},
                                                     {"acceleration", g.acceleration}, {"kv", g.kv},
                                                     {"max-tilt", g.max_tilt}};
  for (const auto& [name, v] : positive) {
    if (!(std::isfinite(v) && v > 0)) e << "guidance " << name << " must be positive (got " << v << "); ";
  }
  if (!(std::isfinite(g.cruise_speed) && g.cruise_speed >= 0)) e << "cruise-speed must be >= 0; ";
  if (!(g.kp >= 0 && g.ki >= 0)) e << "guidance gains must be >= 0; ";
  if (!(g.turn_duration >= 0 && g.turn_duration <= g.hover_leg)) e << "turn duration must fit in a hover leg; ";
  if (e.str().empty() && 2 * g.cruise_speed / g.acceleration > g.cruise_leg)
    e << "cruise-leg " << g.cruise_leg << " s is too short to reach " << g.cruise_speed << " m/s and stop; ";
  return e.str();
}

RoutePoint route_at(const GuidanceConfig& g, double t) {
  RoutePoint r;
  const double cycle = g.hover_leg + g.cruise_leg;
  const long legs_done = t > 0 ? static_cast<long>(std::floor(t / cycle)) : 0;  // completed hover+cruise pairs
  const double tau = t - legs_done * cycle;
  // Leg k's course is k * 90 deg (north, east, south, west); four legs close the square.
  double dist_full = 0, v_full = 0, a_full = 0;
  trapezoid(g.cruise_leg, g.cruise_leg, g.cruise_speed, g.acceleration, dist_full, v_full, a_full);
  for (long k = std::max(0L, legs_done - (legs_done % 4)); k < legs_done; ++k) {
    r.p += dist_full * Vec3(std::cos(k * pi / 2), std::sin(k * pi / 2), 0);
  }
  const long k = legs_done;  // the cruise leg of this cycle
  const Vec3 course(std::cos(k * pi / 2), std::sin(k * pi / 2), 0);
  // Heading: leg k-1's course until the middle of this hover leg, then a smooth step to leg k's.
  SmoothStep turn;
  turn.y0 = Vec4(0, 0, (k - 1) * pi / 2, 0);
  turn.y1 = Vec4(0, 0, k * pi / 2, 0);
  turn.t0 = 0.5 * (g.hover_leg - g.turn_duration);
  turn.duration = g.turn_duration;
  const OutputReference h = k == 0 ? OutputReference{} : turn.at(std::min(tau, g.hover_leg));
  r.psi = heliest::wrap_pi(h.y(2)), r.psi_d = h.yd(2), r.psi_dd = h.ydd(2);
  if (tau > g.hover_leg) {
    double d = 0, v = 0, a = 0;
    trapezoid(tau - g.hover_leg, g.cruise_leg, g.cruise_speed, g.acceleration, d, v, a);
    r.p += d * course, r.v = v * course, r.a = a * course;
    r.cruising = true;
  }
  return r;
}

Guidance::Guidance(const GuidanceConfig& g, const Euler& trim, double h) : g_(g), trim_(trim), h_(h) {}

OutputReference Guidance::initial() const {
  OutputReference r;
  r.y = Vec4(trim_.theta, trim_.phi, 0.0, h_);
  return r;
}

OutputReference Guidance::update(double t, const ObservedState& s, double dt) {
  const RoutePoint rp = route_at(g_, t);
  Vec3 v_cmd = rp.v + g_.kp * (rp.p - s.p_n);
  Vec3 ev = v_cmd - s.v_n;
  ev.z() = 0;
  // Integral with anti-windup: frozen while it alone would ask for more than the tilt limit.
  const double limit = kGravity * std::tan(g_.max_tilt);
  integral_ = (integral_ + g_.ki * dt * ev).cwiseMax(-limit).cwiseMin(limit);
  const Vec3 a = rp.a + g_.kv * ev + integral_;
  // Into the heading frame: forward acceleration wants the nose down, rightward a right bank.
  const double c = std::cos(s.attitude.psi), sn = std::sin(s.attitude.psi);
  const double a_fwd = c * a.x() + sn * a.y(), a_right = -sn * a.x() + c * a.y();
  const double dtheta = std::clamp(-std::atan2(a_fwd, kGravity), -g_.max_tilt, g_.max_tilt);
  const double dphi = std::clamp(std::atan2(a_right, kGravity), -g_.max_tilt, g_.max_tilt);
  OutputReference r;
  r.y = Vec4(trim_.theta + dtheta, trim_.phi + dphi, rp.psi, h_);
  r.yd(2) = rp.psi_d;
  r.ydd(2) = rp.psi_dd;
  return r;
}

}  // namespace heliest_sim

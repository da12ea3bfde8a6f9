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

// The turn route's turn rate, a smooth (cubic) step from 0 to w over T, and the heading it has
// turned through tau seconds into it.
double turn_rate(double w, double T, double tau) {
  const double x = std::clamp(tau / T, 0.0, 1.0);
  return w * x * x * (3 - 2 * x);
}
double turned(double w, double T, double tau) {
  if (tau >= T) return w * (T / 2 + (tau - T));
  const double x = tau / T;
  return w * T * (x * x * x - x * x * x * x / 2);
}

// tau seconds into the turn (after the straight acceleration): the roll-in by Simpson's rule
// (64 panels: the heading is a quartic of time there), then the circle in closed form.
RoutePoint turn_at(const GuidanceConfig& g, const Vec3& p1, double tau) {
  const double V = g.cruise_speed, w = kGravity * std::tan(g.bank) / V, T = g.roll_in;
  const auto course = [](double th) { return Vec3(std::cos(th), std::sin(th), 0); };
  const double t_in = std::min(tau, T);
  const int n = 64;
  Vec3 d = Vec3::Zero();
  for (int i = 0; i <= n; ++i) {
    const double c = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    d += c * course(turned(w, T, t_in * i / n));
  }
  RoutePoint r;
  r.p = p1 + V * t_in / (3.0 * n) * d;
  const double th = turned(w, T, tau), rate = turn_rate(w, T, tau);
  if (tau > T) {  // on the circle: about the centre to the right of the roll-in's end
    const double th2 = turned(w, T, T), R = V / w;
    const Vec3 centre = r.p + R * Vec3(-std::sin(th2), std::cos(th2), 0);
    r.p = centre + R * Vec3(std::sin(th), -std::cos(th), 0);
  }
  r.v = V * course(th);
  r.a = V * rate * Vec3(-std::sin(th), std::cos(th), 0);
  r.psi = heliest::wrap_pi(th), r.psi_d = rate;
  const double x = tau / T;
  r.psi_dd = tau < T ? w * 6 * x * (1 - x) / T : 0.0;
  r.cruising = true;
  return r;
}

RoutePoint manoeuvre_at(const GuidanceConfig& g, double t) {
  RoutePoint r;
  const double tau = t - g.hover_leg, V = g.cruise_speed, tr = V / g.acceleration;
  if (tau <= 0) return r;  // hover at the origin
  const Vec3 north(1, 0, 0);
  if (tau <= tr) {
    r.p = 0.5 * g.acceleration * tau * tau * north, r.v = g.acceleration * tau * north, r.a = g.acceleration * north;
    r.cruising = true;
    return r;
  }
  const Vec3 p1 = 0.5 * V * tr * north;
  if (g.route == Route::kTurn) return turn_at(g, p1, tau - tr);
  // The dash: cruise, then the quick stop, then hover where it stopped.
  const double tc = tau - tr, ts = V / g.stop_deceleration;
  if (tc <= g.cruise_leg) {
    r.p = p1 + V * tc * north, r.v = V * north, r.cruising = true;
  } else if (tc <= g.cruise_leg + ts) {
    const double u = tc - g.cruise_leg;
    r.p = p1 + (V * g.cruise_leg + V * u - 0.5 * g.stop_deceleration * u * u) * north;
    r.v = (V - g.stop_deceleration * u) * north, r.a = -g.stop_deceleration * north, r.cruising = true;
  } else {
    r.p = p1 + (V * g.cruise_leg + 0.5 * V * ts) * north;
  }
  return r;
}

}  // namespace

const char* to_string(Route r) { return r == Route::kTurn ? "turn" : r == Route::kDash ? "dash" : "legs"; }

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
  if (g.route != Route::kLegs) {
    if (!(g.cruise_speed > 0)) e << "a manoeuvre needs a cruise-speed > 0; ";
    if (g.route == Route::kTurn && !(g.bank > 0 && g.bank < g.max_tilt))
      e << "bank must be positive and below max-tilt (" << g.max_tilt / heliest::deg << " deg); ";
    if (g.route == Route::kTurn && !(std::isfinite(g.roll_in) && g.roll_in > 0)) e << "roll-in must be positive; ";
    if (g.route == Route::kDash && !(std::isfinite(g.stop_deceleration) && g.stop_deceleration > 0))
      e << "stop-deceleration must be positive; ";
    return e.str();
  }
  if (!(g.turn_duration >= 0 && g.turn_duration <= g.hover_leg)) e << "turn duration must fit in a hover leg; ";
  if (e.str().empty() && 2 * g.cruise_speed / g.acceleration > g.cruise_leg)
    e << "cruise-leg " << g.cruise_leg << " s is too short to reach " << g.cruise_speed << " m/s and stop; ";
  return e.str();
}

RoutePoint route_at(const GuidanceConfig& g, double t) {
  if (g.route != Route::kLegs) return manoeuvre_at(g, t);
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

// Outer loop for long flights: the attitude/height controller alone holds theta and phi, so the
// aircraft accelerates for ever under any tilt away from trim. Guidance closes position and velocity
// around it: a reference route of hover and cruise legs (a square: north, east, south, west, each
// cruise leg between two hover legs, the heading turned to the next leg's course while hovering), and
// a position-velocity loop producing the theta and phi commands, from whatever state the controller
// is fed (truth, raw sensors, the filters or dead reckoning).
#pragma once

#include <string>

#include "heliest_sim/controller.hpp"
#include "heliest_sim/observer.hpp"

namespace heliest_sim {

// The reference routes (all start with a hover leg at the origin, heading north):
//   legs   the square of hover and cruise legs below;
//   turn   speed up north at `acceleration` to cruise_speed, then a coordinated turn to the right at
//          `bank` for ever (radius V^2 / (g tan bank)), its turn rate rolled in over roll_in seconds;
//   dash   speed up north at `acceleration` to cruise_speed, cruise for cruise_leg, a quick stop at
//          stop_deceleration, then hover.
// The manoeuvres with sustained acceleration in which a tilt sensor reads the vehicle's
// acceleration beside gravity (issue 14): the turn's 30 deg of bank, the dash's start and stop.
enum class Route { kLegs, kTurn, kDash };
// "legs", "turn", "dash": heliest-sim's --guidance names.
const char* to_string(Route r);

struct GuidanceConfig {
  bool enabled = false;
  Route route = Route::kLegs;
  double bank = 30.0 * heliest::deg;  // rad: turn
  double roll_in = 3.0;               // s: turn
  double stop_deceleration = 4.0;     // m/s^2: dash
  double hover_leg = 300.0;     // s
  double cruise_leg = 300.0;    // s
  double cruise_speed = 10.0;   // m/s
  double acceleration = 0.5;    // m/s^2: the reference speed's ramps at each end of a cruise leg
  double turn_duration = 20.0;  // s: the heading's smooth step in the middle of each hover leg
  // Position -> velocity -> acceleration loop (per horizontal axis): v_cmd = v_ref + kp (p_ref - p),
  // a_cmd = a_ref + kv (v_cmd - v) + ki int (v_cmd - v) dt. kv and ki place the velocity loop at
  // about 0.3 rad/s, ten times slower than the attitude loop; kp a third of that again.
  double kp = 0.1;   // 1/s
  double kv = 0.5;   // 1/s
  double ki = 0.08;  // 1/s^2
  double max_tilt = 20.0 * heliest::deg;  // rad: |command - hover trim| per axis
};

// Empty when the configuration is possible; else what is wrong ("; "-terminated items).
std::string validate(const GuidanceConfig& g);

// The reference route at time t: NED position and velocity, acceleration, heading (rad) with its
// rates. Horizontal only (down stays 0); the legs start at the origin with a hover leg.
struct RoutePoint {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero();
  double psi = 0, psi_d = 0, psi_dd = 0;
  bool cruising = false;
};
RoutePoint route_at(const GuidanceConfig& g, double t);

class Guidance {
 public:
  // trim: the hover trim attitude (theta, phi about which the commands tilt); h: commanded height.
  Guidance(const GuidanceConfig& g, const Euler& trim, double h);

  // One outer-loop update from the fed-back state; dt is the time since the previous update.
  OutputReference update(double t, const ObservedState& s, double dt);
  // The reference before the first update: hover at the trim attitude.
  OutputReference initial() const;

 private:
  GuidanceConfig g_;
  Euler trim_;
  double h_;
  Vec3 integral_ = Vec3::Zero();  // ki int (v_cmd - v) dt, NED (m/s^2)
};

}  // namespace heliest_sim

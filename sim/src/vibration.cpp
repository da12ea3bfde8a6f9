#include "heliest_sim/vibration.hpp"

#include <cmath>

namespace heliest_sim {
namespace {

// Adds harmonic h at angular frequency w: its value at t (integral false) or its integral over [t0, t1].
// The integral of sin(w t + p), (cos(w t0 + p) - cos(w t1 + p)) / w, as the product
// sin(w t_mid + p) 2 sin(w (t1 - t0) / 2) / w: no cancellation of two nearly equal cosines when
// w (t1 - t0) is small, and the interval's phase from the difference of the times rather than of two
// phases that grow with the flight (hours at 160 rad/s: 1e7 rad, each rounded to 2e-9).
void add(const Harmonic& h, double w, double t0, double t1, bool integral, VibrationIncrement& out) {
  const double mid = 0.5 * (t0 + t1), span = 2.0 * std::sin(0.5 * w * (t1 - t0)) / w;
  for (int i = 0; i < 3; ++i) {
    const double s = integral ? std::sin(w * mid + h.phase(i)) * span : std::sin(w * t0 + h.phase(i));
    out.specific_force(i) += h.specific_force(i) * s;
    out.rate(i) += h.rate(i) * s;
  }
}

VibrationIncrement evaluate(const VibrationConfig& c, const RotorHarmonics& r, double t0, double t1, bool integral) {
  VibrationIncrement v;
  if (!c.enabled || !(r.omega > 0) || r.blades < 1) return v;
  add(c.once, r.omega, t0, t1, integral, v);
  add(c.blade, r.blades * r.omega, t0, t1, integral, v);
  return v;
}

}  // namespace

VibrationIncrement vibration_at(const VibrationConfig& c, const RotorHarmonics& r, double t) {
  return evaluate(c, r, t, t, false);
}

VibrationIncrement vibration_integral(const VibrationConfig& c, const RotorHarmonics& r, double t0, double t1) {
  return evaluate(c, r, t0, t1, true);
}

}  // namespace heliest_sim

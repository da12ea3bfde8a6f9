#pragma once
// The one constants header: every pi, degree and standard gravity in heliest (library, simulator,
// tools and tests) comes from here. Exact or defined values only; model parameters live with
// their models.

namespace heliest {

/// pi, without relying on the non-standard M_PI.
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double two_pi = 2.0 * pi;
/// One degree in radians: multiply a value in degrees by deg to get radians.
inline constexpr double deg = pi / 180.0;
/// Standard gravity g0 (m/s^2), exact by definition (CGPM 1901). Used where the paper and the
/// sensors' data sheets mean "g"; position-dependent gravity is the models' business.
inline constexpr double g0 = 9.80665;

}  // namespace heliest

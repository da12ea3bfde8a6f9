#pragma once
// Gravity and Earth rotation in the coupled filter's navigation frame (docs/ins.md, eqs. I1-I4).
//
// The navigation frame is the local north-east-down tangent frame at the origin (latitude phi0,
// ellipsoidal height h0), fixed to the Earth, as everywhere in heliest. In it:
//   Earth rate       omega_ie = Omega [cos phi0, 0, -sin phi0]                               (I1)
//   normal gravity   gamma(phi, h) = gamma_e (1 + k sin^2 phi) / sqrt(1 - e^2 sin^2 phi)
//                                    * (1 - 2 h (1 + f + m - 2 f sin^2 phi) / a + 3 h^2 / a^2)   (I2)
//   (Somigliana's closed form on the WGS-84 ellipsoid, with the second-order free-air expansion in
//   height, whose coefficients are first order in f: 5e-8 m/s^2 off the exact field at 500 m; gravity plus the centrifugal acceleration of the Earth's rotation, "plumb-line" gravity)
//   at position p:   g_n(p) = gamma(phi0, h0 - p_D) [-p_N / a, -p_E / a, 1]                  (I3)
//   (the plumb line turns back towards the Earth's centre by the horizontal distance over the radius:
//   the Schuler coupling of a tangent-plane navigator), and its gradient
//                    G = d g_n / d p = gamma / a diag(-1, -1, 2 (1 + f + m - 2 f sin^2 phi0))  (I4)
// The change of the centrifugal term across the flight (Omega^2 |p|, 5e-6 m/s^2 at 1 km) and the
// horizontal gradient's latitude dependence are left out; both are far below any accelerometer's
// bias stability.

#include <cmath>

#include "heliest/math/types.hpp"

namespace heliest {
namespace ins {

/// WGS-84 defining and derived constants (NIMA TR8350.2, 3rd ed., tables 3.1-3.4).
struct Wgs84 {
  static constexpr double a = 6378137.0;                     ///< semi-major axis, m
  static constexpr double f = 1.0 / 298.257223563;           ///< flattening
  static constexpr double omega = 7.292115e-5;               ///< Earth's rotation rate, rad/s
  static constexpr double gamma_e = 9.7803253359;            ///< normal gravity at the equator, m/s^2
  static constexpr double k = 0.00193185265241;              ///< Somigliana's constant
  static constexpr double e2 = 6.69437999014e-3;             ///< first eccentricity squared
  static constexpr double m = 0.00344978650684;              ///< omega^2 a^2 b / GM
};

/// Eq. I2's two factors that depend on the latitude alone, from s2 = sin^2 phi: the surface
/// gravity gamma_e (1 + k s2) / sqrt(1 - e^2 s2) and the height term's 1 + f + m - 2 f s2.
template <typename Scalar>
Scalar surface_gravity(Scalar s2) {
  using W = Wgs84;
  using S = Scalar;
  return S(W::gamma_e) * (S(1) + S(W::k) * s2) / std::sqrt(S(1) - S(W::e2) * s2);
}
template <typename Scalar>
Scalar height_coefficient(Scalar s2) {
  using W = Wgs84;
  using S = Scalar;
  return S(1) + S(W::f) + S(W::m) - S(2.0 * W::f) * s2;
}

/// Eq. I2 from its latitude factors and the height h (m).
template <typename Scalar>
Scalar normal_gravity_at_height(Scalar surface, Scalar coefficient, Scalar h) {
  using W = Wgs84;
  using S = Scalar;
  return surface * (S(1) - S(2) * h * coefficient / S(W::a) + S(3) * h * h / S(W::a * W::a));
}

/// Normal gravity (m/s^2, positive down) at geodetic latitude phi (rad) and ellipsoidal height h (m), eq. I2.
template <typename Scalar>
Scalar normal_gravity(Scalar phi, Scalar h) {
  // In Scalar (the same operations in the same order as in double): a float build links no double.
  const Scalar s2 = std::sin(phi) * std::sin(phi);
  return normal_gravity_at_height(surface_gravity(s2), height_coefficient(s2), h);
}

template <typename Scalar>
struct NavConstants;

/// The navigation frame's place on the Earth and what follows from it.
template <typename Scalar>
struct NavFrame {
  Scalar latitude = Scalar(0);  ///< rad, geodetic, of the origin
  Scalar height = Scalar(0);    ///< m, ellipsoidal, of the origin
  bool earth_rotation = true;   ///< false: a non-rotating Earth (omega_ie = 0, no Coriolis)
  /// m/s^2, > 0: a flat Earth (a simulator's world): gravity this, straight down everywhere, no
  /// gradient. 0: WGS-84 normal gravity at the position (eqs. I2-I4).
  Scalar flat_gravity = Scalar(0);

  /// Eq. I1 (zero when earth_rotation is off).
  Vector3<Scalar> earth_rate() const;
  /// Eq. I3: gravity (NED, m/s^2) at p (NED from the origin, m).
  Vector3<Scalar> gravity(const Vector3<Scalar>& p) const;
  /// Eq. I4: d gravity / d p at p (diagonal).
  Vector3<Scalar> gravity_gradient(const Vector3<Scalar>& p) const;
};

/// What eqs. I1-I4 take from a NavFrame, its trigonometry done once: a filter's step builds one and
/// evaluates gravity (twice), its gradient and the Earth's rate from it (NavFrame's own functions
/// build one per call; both give the same bits).
template <typename Scalar>
struct NavConstants {
  Vector3<Scalar> omega_ie = Vector3<Scalar>::Zero();  ///< eq. I1
  Scalar height = Scalar(0);
  Scalar flat_gravity = Scalar(0);
  Scalar surface = Scalar(0);      ///< gamma(phi0, 0)
  Scalar coefficient = Scalar(0);  ///< 1 + f + m - 2 f sin^2 phi0

  NavConstants() = default;
  explicit NavConstants(const NavFrame<Scalar>& nav)
      : omega_ie(nav.earth_rate()), height(nav.height), flat_gravity(nav.flat_gravity) {
    const Scalar s2 = std::sin(nav.latitude) * std::sin(nav.latitude);
    surface = surface_gravity(s2);
    coefficient = height_coefficient(s2);
  }

  const Vector3<Scalar>& earth_rate() const { return omega_ie; }

  Vector3<Scalar> gravity(const Vector3<Scalar>& p) const {
    if (flat_gravity > Scalar(0)) return Vector3<Scalar>(Scalar(0), Scalar(0), flat_gravity);
    const Scalar g = normal_gravity_at_height(surface, coefficient, height - p.z());
    const Scalar inv_a = Scalar(1.0 / Wgs84::a);
    return Vector3<Scalar>(-g * p.x() * inv_a, -g * p.y() * inv_a, g);
  }

  Vector3<Scalar> gravity_gradient(const Vector3<Scalar>& p) const {
    if (flat_gravity > Scalar(0)) return Vector3<Scalar>::Zero();
    const Scalar g = normal_gravity_at_height(surface, coefficient, height - p.z());
    const Scalar inv_a = Scalar(1.0 / Wgs84::a);
    return Vector3<Scalar>(-g * inv_a, -g * inv_a, Scalar(2) * g * inv_a * coefficient);
  }
};

template <typename Scalar>
Vector3<Scalar> NavFrame<Scalar>::earth_rate() const {
  if (!earth_rotation) return Vector3<Scalar>::Zero();
  const Scalar w = Scalar(Wgs84::omega);
  return Vector3<Scalar>(w * std::cos(latitude), Scalar(0), -w * std::sin(latitude));
}
template <typename Scalar>
Vector3<Scalar> NavFrame<Scalar>::gravity(const Vector3<Scalar>& p) const {
  return NavConstants<Scalar>(*this).gravity(p);
}
template <typename Scalar>
Vector3<Scalar> NavFrame<Scalar>::gravity_gradient(const Vector3<Scalar>& p) const {
  return NavConstants<Scalar>(*this).gravity_gradient(p);
}

}  // namespace ins
}  // namespace heliest

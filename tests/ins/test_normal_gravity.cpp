// Normal gravity (normal_gravity.hpp, eq. I2) against GeographicLib's NormalGravity for WGS-84 (the
// closed-form ellipsoidal field, not a series in height): Somigliana's surface value to rounding, the
// second-order height expansion to its truncation (third order in h / a) over a helicopter's
// heights; the gradient (eq. I4) against a difference of GeographicLib's values; the Earth rate.

#include <gtest/gtest.h>

#include <cmath>

#include <GeographicLib/NormalGravity.hpp>

#include "heliest/ins/normal_gravity.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

double reference_gravity(double lat_deg, double h) {
  double gy = 0, gz = 0;
  GeographicLib::NormalGravity::WGS84().Gravity(lat_deg, h, gy, gz);
  return std::hypot(gy, gz);
}

TEST(NormalGravity, SurfaceValueMatchesGeographicLibEverywhere) {
  for (double lat = -90; lat <= 90; lat += 7.5) {
    const double ref = GeographicLib::NormalGravity::WGS84().SurfaceGravity(lat);
    EXPECT_NEAR(heliest::ins::normal_gravity(lat * heliest::deg, 0.0), ref, 1e-9) << "latitude " << lat;
  }
}

TEST(NormalGravity, HeightExpansionWithinItsThirdOrderTerm) {
  for (double lat : {0.0, 34.0, 60.0, 89.0})
    for (double h : {-400.0, 0.0, 500.0, 3000.0, 9000.0}) {
      const double ref = reference_gravity(lat, h);
      // The expansion's coefficients are first order in the flattening f, so it is off by
      // O(f^2 h / a) relative, and by O((h / a)^3) (each times a constant of order 1).
      const double ha = std::fabs(h) / heliest::ins::Wgs84::a, f = heliest::ins::Wgs84::f;
      const double bound = 9.8 * (5.0 * f * f * 2.0 * ha + 4.0 * ha * ha * ha) + 1e-9;
      EXPECT_NEAR(heliest::ins::normal_gravity(lat * heliest::deg, h), ref, bound) << lat << " deg, " << h << " m";
    }
}

TEST(NormalGravity, VerticalGradientMatchesADifferenceOfTheReference) {
  heliest::ins::NavFrame<double> nav;
  nav.latitude = 34.0 * heliest::deg;
  nav.height = 200.0;
  const double dh = 10.0;
  const double ref = (reference_gravity(34.0, 200.0 - dh) - reference_gravity(34.0, 200.0 + dh)) / (2 * dh);  // per m down
  EXPECT_NEAR(nav.gravity_gradient(Eigen::Vector3d::Zero()).z(), ref, 1e-3 * std::fabs(ref));
  // Horizontal: the plumb line turns back to the centre, -g / a per metre.
  const Eigen::Vector3d g1 = nav.gravity(Eigen::Vector3d(1000.0, 0, 0));
  EXPECT_NEAR(g1.x() / 1000.0, nav.gravity_gradient(Eigen::Vector3d::Zero()).x(), 1e-12);
  EXPECT_NEAR(std::atan2(-g1.x(), g1.z()), 1000.0 / heliest::ins::Wgs84::a, 1e-9);
}

TEST(NormalGravity, EarthRateIsWgs84sInTheLocalFrame) {
  heliest::ins::NavFrame<double> nav;
  nav.latitude = 34.0 * heliest::deg;
  const Eigen::Vector3d W = nav.earth_rate();
  EXPECT_NEAR(W.norm(), 7.292115e-5, 1e-15);
  EXPECT_NEAR(std::atan2(-W.z(), W.x()), nav.latitude, 1e-12);  // north and up components
  EXPECT_EQ(W.y(), 0.0);
  nav.earth_rotation = false;
  EXPECT_EQ(nav.earth_rate(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace heliest::test

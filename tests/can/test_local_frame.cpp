// WGS-84 geodetic <-> local NED: against the ellipsoid's radii of curvature for small offsets, a
// known far point (the pole seen from the equator: the semi-minor axis), and round trips over a
// 20 km box at several latitudes.
#include <gtest/gtest.h>


#include "can/local_frame.hpp"
#include "heliest/common/constants.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::io {
namespace {

constexpr double kDeg = deg;

// The WGS-84 defining constants, the oracle's own (the code under test takes them from GeographicLib).
namespace wgs84 {
constexpr double kA = 6378137.0;            // semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;  // flattening
constexpr double kE2 = kF * (2.0 - kF);     // first eccentricity squared
}  // namespace wgs84

TEST(LocalFrame, KnownFarPoints) {
  // About (0, 0, 0) the local axes are north = ECEF z, east = ECEF y, down = -ECEF x, from (a, 0, 0).
  const LocalFrame frame({0, 0, 0});
  const Ned pole = frame.to_ned({90 * kDeg, 0, 0});
  EXPECT_NEAR(pole.north, wgs84::kA * (1 - wgs84::kF), 1e-5);  // semi-minor axis b = a (1 - f)
  EXPECT_NEAR(pole.east, 0, 1e-6);
  EXPECT_NEAR(pole.down, wgs84::kA, 1e-6);
  const Ned quarter = frame.to_ned({0, 90 * kDeg, 100});
  EXPECT_NEAR(quarter.east, wgs84::kA + 100, 1e-6);
  EXPECT_NEAR(quarter.down, wgs84::kA, 1e-6);
  const Geodetic back = frame.to_geodetic(quarter);
  EXPECT_NEAR(back.latitude, 0, 1e-15);
  EXPECT_NEAR(back.longitude, 90 * kDeg, 1e-15);
  EXPECT_NEAR(back.altitude, 100, 1e-8);
}

TEST(LocalFrame, SmallOffsetsFollowTheRadiiOfCurvature) {
  using namespace wgs84;
  for (double lat_deg : {0.0, 34.02, 60.0, -45.0}) {
    const double lat = lat_deg * kDeg, s = std::sin(lat);
    const double m = kA * (1 - kE2) / std::pow(1 - kE2 * s * s, 1.5);  // meridian radius
    const double n = kA / std::sqrt(1 - kE2 * s * s);                  // prime vertical radius
    const LocalFrame frame({lat, -118 * kDeg, 50});
    const Ned north = frame.to_ned({lat + 1e-7, -118 * kDeg, 50});
    EXPECT_NEAR(north.north, (m + 50) * 1e-7, 1e-6) << lat_deg;
    EXPECT_NEAR(north.east, 0, 1e-9);
    const Ned east = frame.to_ned({lat, -118 * kDeg + 1e-7, 50});
    EXPECT_NEAR(east.east, (n + 50) * std::cos(lat) * 1e-7, 1e-6) << lat_deg;
    const Ned up = frame.to_ned({lat, -118 * kDeg, 60});
    EXPECT_NEAR(up.down, -10, 1e-9);
    EXPECT_NEAR(up.north, 0, 1e-9);
  }
}

TEST(LocalFrame, RoundTripsWithinAMicrometre) {
  heliest_support::Rng rng(12);
  const auto u = [&](heliest_support::Rng& g) { return g.uniform(-10000, 10000); };
  for (double lat_deg : {0.0, 34.02, 71.0, -33.9}) {
    const LocalFrame frame({lat_deg * kDeg, 151.2 * kDeg, 30});
    for (int i = 0; i < 1000; ++i) {
      const Ned p{u(rng), u(rng), u(rng) / 20};
      const Ned q = frame.to_ned(frame.to_geodetic(p));
      ASSERT_NEAR(q.north, p.north, 1e-6);
      ASSERT_NEAR(q.east, p.east, 1e-6);
      ASSERT_NEAR(q.down, p.down, 1e-6);
    }
  }
}

}  // namespace
}  // namespace heliest::io

// adaptive_noise.hpp against geometric oracles, float and double:
//  - Monte Carlo over random disturbance directions of a given size: the tilt of the apparent
//    vertical never exceeds asin(|d| / g), comes within 1 % of it, and gravity_disturbance with
//    gain 1 is the sine of that largest tilt for a disturbance along the vertical (where the
//    norm shows all of |d|); with gain sqrt(2) its mean square matches the tilt's for isotropic
//    disturbances (the documented calibration);
//  - a perpendicular disturbance tilts by atan(|d| / g) while the norm barely changes (why the
//    formula is a weight, not a bound);
//  - magnetic_dip against fields built by hand with a known dip, at random attitudes and pitch 90;
//  - field_sigma and field_disturbance against their terms computed from a field scaled and turned
//    in its vertical plane.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "heliest/attitude/adaptive_noise.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

template <typename Scalar>
class AdaptiveNoise : public ::testing::Test {};
TYPED_TEST_SUITE(AdaptiveNoise, Scalars, ScalarNames);

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// A JPL quaternion of a random attitude and its body_to_nav, by Eigen.
template <typename S>
Quaternion<S> random_attitude(Rng& rng, Eigen::Matrix3d& R) {
  const Eigen::Vector3d a = rng.unit3() * (pi * rng.uniform());
  R = Eigen::AngleAxisd(a.norm(), a.normalized()).toRotationMatrix();
  const Eigen::Quaterniond e(R);
  return Quaternion<S>(S(e.x()), S(e.y()), S(e.z()), S(e.w()));
}

TYPED_TEST(AdaptiveNoise, GravitySigmaAgainstTheTiltOfRandomDisturbances) {
  using S = TypeParam;
  Rng rng(21);
  const Eigen::Vector3d f_nav(0, 0, -g0);
  for (double d_size : {0.05 * g0, 0.3 * g0, 0.8 * g0}) {
    const double bound = std::asin(d_size / g0);
    double worst = 0, tilt2 = 0, term2 = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      Eigen::Matrix3d R;
      const Quaternion<S> q = random_attitude<S>(rng, R);
      (void)q;
      const Eigen::Vector3d d = rng.unit3() * d_size;
      const Eigen::Vector3d f_body = R.transpose() * (f_nav + d);
      const double tilt = angle_between(f_nav + d, f_nav);
      worst = std::max(worst, tilt);
      EXPECT_LE(tilt, bound + 1e-12);
      const double s = double(gravity_disturbance<S>(f_body.cast<S>(), f_nav.cast<S>(), S(std::sqrt(2.0))));
      EXPECT_LE(s, std::sqrt(2.0) * d_size / g0 + 1e-5);  // the norm sees at most |d|
      tilt2 += tilt * tilt / n;
      term2 += s * s / n;
    }
    EXPECT_GT(worst, 0.99 * bound) << "the bound is reached by some direction";
    // Gain 1, sigma0 0, a disturbance along the vertical: the sine of the largest tilt of its size.
    const Eigen::Vector3d along = f_nav * (1 + d_size / g0);
    EXPECT_NEAR(double(gravity_disturbance<S>(along.cast<S>(), f_nav.cast<S>(), S(1))), std::sin(bound), 1e-6);
    // Gain sqrt(2): calibrated in the mean square for small isotropic disturbances (first order).
    std::printf("|d| = %.2f g: max tilt %.4f rad (bound %.4f), RMS tilt %.4f, RMS sigma(gain sqrt 2) %.4f\n",
                d_size / g0, worst, bound, std::sqrt(tilt2), std::sqrt(term2));
    if (d_size <= 0.05 * g0) {
      EXPECT_NEAR(term2 / tilt2, 1.0, 0.05);
    }
  }
}

TYPED_TEST(AdaptiveNoise, APerpendicularDisturbanceTiltsWithoutShowingInTheNorm) {
  using S = TypeParam;
  const Eigen::Vector3d f_nav(0, 0, -g0), d(2.0, 0, 0);  // a steady turn's centripetal acceleration
  const double tilt = angle_between(f_nav + d, f_nav);
  EXPECT_NEAR(tilt, std::atan(2.0 / g0), 1e-12);
  const double s = double(gravity_disturbance<S>(Vector3<S>((f_nav + d).cast<S>()), f_nav.cast<S>(), S(1)));
  // The norm changes by |d|^2 / (2 g) only: the sigma it gives is far below the tilt.
  EXPECT_NEAR(s, ((f_nav + d).norm() - g0) / g0, is_float<S> ? 1e-6 : 1e-12);
  EXPECT_LT(s, 0.2 * tilt);
}

TYPED_TEST(AdaptiveNoise, GravitySigmaCombinesInQuadratureAndHandlesDegenerateInput) {
  using S = TypeParam;
  const Vector3<S> f_nav(S(0), S(0), S(-g0)), f_body(S(0), S(3), S(-g0 - 4));
  const double d = std::sqrt(9 + (g0 + 4) * (g0 + 4)) - g0;
  EXPECT_NEAR(double(gravity_sigma<S>(S(0.03), f_body, f_nav, S(0.5))), std::sqrt(0.03 * 0.03 + std::pow(0.5 * d / g0, 2)),
              1e-6);
  EXPECT_EQ(gravity_sigma<S>(S(0.03), f_nav, f_nav, S(1)), S(0.03));  // no disturbance: sigma0
  EXPECT_EQ(gravity_sigma<S>(S(0.03), f_body, Vector3<S>::Zero(), S(1)), std::numeric_limits<S>::infinity());
  EXPECT_TRUE(std::isnan(gravity_sigma<S>(S(0.03), f_body, Vector3<S>(std::numeric_limits<S>::quiet_NaN(), S(0), S(0)), S(1))));
  EXPECT_EQ(gravity_disturbance<S>(f_body, Vector3<S>::Zero(), S(1)), std::numeric_limits<S>::infinity());
  EXPECT_TRUE(std::isnan(gravity_disturbance<S>(f_body, Vector3<S>(std::numeric_limits<S>::quiet_NaN(), S(0), S(0)), S(1))));
}

TYPED_TEST(AdaptiveNoise, DipOfAHandBuiltFieldAtEveryAttitude) {
  using S = TypeParam;
  Rng rng(22);
  for (double dip_deg : {-80.0, -30.0, 0.0, 45.0, 66.0, 89.0}) {
    const double dip = dip_deg * deg, heading = 0.4;
    // H cos(dip) toward magnetic north (heading), H sin(dip) down.
    const Eigen::Vector3d m_nav = 0.5 * Eigen::Vector3d(std::cos(dip) * std::cos(heading),
                                                        std::cos(dip) * std::sin(heading), std::sin(dip));
    for (int i = 0; i < 50; ++i) {
      Eigen::Matrix3d R;
      Quaternion<S> q = random_attitude<S>(rng, R);
      if (i == 0) {  // pitch +90 deg exactly: nose up
        R = Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
        const Eigen::Quaterniond e(R);
        q = Quaternion<S>(S(e.x()), S(e.y()), S(e.z()), S(e.w()));
      }
      const Eigen::Vector3d m_body = R.transpose() * m_nav;
      EXPECT_NEAR(double(magnetic_dip<S>(q, m_body.cast<S>())), dip, is_float<S> ? 3e-6 : 1e-12) << dip_deg << " " << i;
    }
  }
}

TYPED_TEST(AdaptiveNoise, FieldSigmaFromAFieldScaledAndTurnedInItsVerticalPlane) {
  using S = TypeParam;
  Rng rng(23);
  const double dip = 60 * deg, heading = -1.0;
  const Eigen::Vector3d m_ref = 0.48 * Eigen::Vector3d(std::cos(dip) * std::cos(heading),
                                                       std::cos(dip) * std::sin(heading), std::sin(dip));
  // The horizontal axis perpendicular to the field's vertical plane: turning about it changes the dip.
  const Eigen::Vector3d axis = Eigen::Vector3d(-std::sin(heading), std::cos(heading), 0);
  for (double scale : {1.0, 0.7, 1.3}) {
    for (double turn_deg : {0.0, 5.0, -12.0}) {
      // Turning within the field's vertical plane changes the dip by the turn's angle.
      const Eigen::Vector3d m_dist = scale * (Eigen::AngleAxisd(turn_deg * deg, axis) * m_ref);
      const double dip_dist = std::atan2(m_dist.z(), std::hypot(m_dist.x(), m_dist.y()));
      EXPECT_NEAR(std::fabs(dip_dist - dip), std::fabs(turn_deg) * deg, 1e-12);
      Eigen::Matrix3d R;
      const Quaternion<S> q = random_attitude<S>(rng, R);
      const Eigen::Vector3d m_body = R.transpose() * m_dist;
      const double s0 = 0.04, gs = 0.5, gd = 2.0;
      const double expected = std::sqrt(s0 * s0 + std::pow(gs * (scale - 1), 2) + std::pow(gd * (dip_dist - dip), 2));
      EXPECT_NEAR(double(field_sigma<S>(S(s0), m_body.cast<S>(), q, m_ref.cast<S>(), S(gs), S(gd))), expected,
                  is_float<S> ? 2e-5 : 1e-10)
          << scale << " " << turn_deg;
      // The disturbance alone: the same terms without sigma0.
      EXPECT_NEAR(double(field_disturbance<S>(m_body.cast<S>(), q, m_ref.cast<S>(), S(gs), S(gd))),
                  std::hypot(gs * (scale - 1), gd * (dip_dist - dip)), is_float<S> ? 2e-5 : 1e-10);
    }
  }
  EXPECT_EQ(field_sigma<S>(S(0.04), Vector3<S>(S(1), S(0), S(0)), Quaternion<S>(), Vector3<S>::Zero(), S(1), S(1)),
            std::numeric_limits<S>::infinity());
}

}  // namespace
}  // namespace heliest::test

// Typed property suite (float and double) of vector_sensors.hpp, the accelerometer-as-inclinometer
// and magnetometer-as-compass conversion. The oracle is built with Eigen's AngleAxis rotations (not
// heliest's Euler or quaternion code): a known attitude (roll, pitch, yaw) gives R = Rz Ry Rx, gravity
// and a known Earth field (with declination) are rotated into body axes, and the conversion must give
// the attitude back. The degenerate inputs (zero, NaN, Inf, pitch near +-90 deg, a vertical field)
// must give a status and leave the outputs untouched.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "heliest/attitude/vector_sensors.hpp"
#include "support/edge_cases.hpp"
#include "support/rng.hpp"
#include "support/scalars.hpp"

namespace heliest::test {
namespace {

Eigen::Matrix3d body_to_ned(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}
double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2 * pi)); }

// An Earth field: 0.2 G horizontal, 0.45 G down (mid-northern latitudes), declination 12 deg east.
constexpr double kH = 0.2, kZ = 0.45, kDecl = 12 * deg;
Eigen::Vector3d earth_field(double declination) { return {kH * std::cos(declination), kH * std::sin(declination), kZ}; }

template <typename S>
class VectorSensors : public ::testing::Test {
 protected:
  /// Converts the body vectors of (roll, pitch, yaw) and checks the angles come back within a bound
  /// of a few ulps amplified by 1/cos(pitch) (roll's conditioning near the vertical).
  void round_trip(double roll, double pitch, double yaw, double specific_force_norm, const std::string& what) {
    const Eigen::Matrix3d R = body_to_ned(roll, pitch, yaw);
    const Eigen::Vector3d f = R.transpose() * Eigen::Vector3d(0, 0, -specific_force_norm);
    const Eigen::Vector3d m = R.transpose() * earth_field(kDecl);
    const double eps = std::numeric_limits<S>::epsilon();
    const double tol = 64 * eps / std::cos(pitch);
    Tilt<S> t;
    ASSERT_EQ(tilt_from_specific_force<S>(f.cast<S>(), t), Status::ok) << what;
    EXPECT_LT(angle_diff(double(t.roll), roll), tol) << what;
    EXPECT_LT(std::abs(double(t.pitch) - pitch), tol) << what;
    S psi = S(0);
    ASSERT_EQ(heading_from_magnetic_field<S>(m.cast<S>(), S(roll), S(pitch), S(kDecl), psi), Status::ok) << what;
    EXPECT_LT(angle_diff(double(psi), yaw), tol) << what;
    EXPECT_GE(double(psi), -double(S(pi))) << what;  // wrap_pi: [-Scalar(pi), Scalar(pi))
    EXPECT_LT(double(psi), double(S(pi))) << what;
    // The heading from the accelerometer's own tilt (the conversion chain the Estimator uses while
    // aligning).
    Euler<S> e;
    ASSERT_EQ(attitude_from_vectors<S>(f.cast<S>(), m.cast<S>(), S(kDecl), e), Status::ok) << what;
    EXPECT_LT(angle_diff(double(e.psi), yaw), 4 * tol) << what;
  }
};
TYPED_TEST_SUITE(VectorSensors, Scalars, ScalarNames);

TYPED_TEST(VectorSensors, RandomAttitudesRoundTrip) {
  Rng rng(1201);
  for (int i = 0; i < 2000; ++i) {
    const double roll = (2 * rng.uniform() - 1) * pi, yaw = (2 * rng.uniform() - 1) * pi;
    const double pitch = (2 * rng.uniform() - 1) * 88 * deg;
    const double norm = g0 * (0.2 + 2 * rng.uniform());  // only the direction matters
    this->round_trip(roll, pitch, yaw, norm, "sample " + std::to_string(i));
  }
}

TYPED_TEST(VectorSensors, EdgeCaseAnglesRoundTrip) {
  using S = TypeParam;
  for (const EdgeCase& c : angle_edge_cases<S>()) {
    for (const double sign : {1.0, -1.0}) {
      const double a = sign * c.value;
      this->round_trip(a, 0.3, -1.1, g0, "roll " + c.name);
      // Pitch in [-pi/2, pi/2]: the edge angles halved. Within 1 deg of the vertical (the angles
      // near pi, halved) the tilt is refused with a status, as documented.
      if (std::abs(a / 2) < 88.9 * deg) {
        this->round_trip(0.2, a / 2, 2.0, g0, "pitch/2 " + c.name);
      } else if (std::abs(a / 2) > 89.1 * deg) {
        const Eigen::Vector3d f = body_to_ned(0.2, a / 2, 2.0).transpose() * Eigen::Vector3d(0, 0, -g0);
        Tilt<S> t;
        EXPECT_EQ(tilt_from_specific_force<S>(f.cast<S>(), t), Status::degenerate_vector) << c.name;
      }
      this->round_trip(-0.4, 0.1, a, g0, "yaw " + c.name);
    }
  }
  // Both sides of the tilt degeneracy threshold (|pitch| 89 deg): just inside still converts.
  this->round_trip(0.5, 88.9 * deg, 1.0, g0, "pitch 88.9 deg");
  this->round_trip(0.5, -88.9 * deg, 1.0, g0, "pitch -88.9 deg");
}

// An independent formula for the tilt: the gravity direction d = -f/|f| in body axes is the third
// row of R (the NED down axis in body axes); pitch is the elevation of the nose below the horizon,
// asin(-d_x) ... i.e. with the apparent-vertical cosines: sin(pitch) = f_x/|f|, and roll from
// tan(roll) = d_y / d_z. Checked on vectors not built from angles.
TYPED_TEST(VectorSensors, TiltMatchesDirectionCosines) {
  using S = TypeParam;
  Rng rng(1202);
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d f = rng.unit3() * (1 + 20 * rng.uniform());
    if (std::hypot(f.y(), f.z()) < 0.05 * f.norm()) continue;
    Tilt<S> t;
    ASSERT_EQ(tilt_from_specific_force<S>(f.cast<S>(), t), Status::ok);
    const Eigen::Vector3d d = -f.normalized();
    const double tol = 200 * std::numeric_limits<S>::epsilon();
    EXPECT_NEAR(std::sin(double(t.pitch)), -d.x(), tol);
    // The body-z and body-y components of the vertical: cos(pitch) cos(roll) and cos(pitch) sin(roll).
    EXPECT_NEAR(std::cos(double(t.pitch)) * std::cos(double(t.roll)), d.z(), tol);
    EXPECT_NEAR(std::cos(double(t.pitch)) * std::sin(double(t.roll)), d.y(), tol);
  }
}

// Heading against an independent construction: the horizontal plane of the tilted body is spanned
// by the nose direction projected on the horizontal; heading is the angle of the field's horizontal
// projection measured from that nose direction, counter-rotated (the nose is psi east of north).
TYPED_TEST(VectorSensors, HeadingMatchesHorizontalProjection) {
  using S = TypeParam;
  Rng rng(1203);
  for (int i = 0; i < 1000; ++i) {
    const double roll = (2 * rng.uniform() - 1) * pi, pitch = (2 * rng.uniform() - 1) * 80 * deg;
    const Eigen::Vector3d m_body = rng.unit3();
    // The field in a frame that is level and has the body's heading: R_level = Ry(pitch) Rx(roll).
    const Eigen::Matrix3d tilt = body_to_ned(roll, pitch, 0.0);
    const Eigen::Vector3d m_level = tilt * m_body;
    if (std::hypot(m_level.x(), m_level.y()) < 0.05) continue;
    // The field points psi_m west of the nose: the nose is psi_m east of magnetic north.
    const double expected = std::atan2(-m_level.y(), m_level.x()) + 0.1;
    S psi = S(0);
    ASSERT_EQ(heading_from_magnetic_field<S>(m_body.cast<S>(), S(roll), S(pitch), S(0.1), psi), Status::ok);
    EXPECT_LT(angle_diff(double(psi), expected), 200 * std::numeric_limits<S>::epsilon());
  }
}

// heading_jacobian against a central difference of the conversion itself: the true attitude is
// R_hat exp([delta x]) (Eigen's AngleAxis), the field rotated into its body axes, the heading
// compensated with R_hat's roll and pitch held fixed.
TYPED_TEST(VectorSensors, HeadingJacobianMatchesNumericalDerivative) {
  using S = TypeParam;
  Rng rng(1204);
  for (int i = 0; i < 300; ++i) {
    const double roll = (2 * rng.uniform() - 1) * 1.2, pitch = (2 * rng.uniform() - 1) * 1.2;
    const double yaw = (2 * rng.uniform() - 1) * pi;
    const Eigen::Matrix3d R = body_to_ned(roll, pitch, yaw);
    const auto psi_of = [&](const Eigen::Vector3d& d) {
      const Eigen::Matrix3d Rt = R * (d.norm() > 0 ? Eigen::AngleAxisd(d.norm(), d.normalized()).toRotationMatrix()
                                                   : Eigen::Matrix3d::Identity());
      double psi = 0;
      EXPECT_EQ(heading_from_magnetic_field<double>(Rt.transpose() * earth_field(0), roll, pitch, 0.0, psi), Status::ok);
      return psi;
    };
    const double hstep = 1e-6;
    Eigen::Vector3d numeric;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * hstep;
      numeric(j) = std::remainder(psi_of(d) - psi_of(-d), 2 * pi) / (2 * hstep);
    }
    Vector3<S> row;
    const Eigen::Vector3d m = R.transpose() * earth_field(0);
    ASSERT_EQ(heading_jacobian<S>(m.cast<S>(), S(roll), S(pitch), row), Status::ok);
    EXPECT_LT((row.template cast<double>() - numeric).norm(), is_float<S> ? 1e-4 : 1e-7) << i;
  }
  // Level with the field's dip of 66 deg: a roll error moves the heading by tan(dip) sin(yaw)...
  // only the structure is checked here: the yaw row is the vertical axis (d psi / d delta_z = 1
  // when level).
  Vector3<S> row;
  ASSERT_EQ(heading_jacobian<S>(earth_field(0).cast<S>(), S(0), S(0), row), Status::ok);
  EXPECT_NEAR(double(row.z()), 1.0, 1e-6);
  EXPECT_EQ(heading_jacobian<S>(Vector3<S>::Zero(), S(0), S(0), row), Status::degenerate_vector);
}

TYPED_TEST(VectorSensors, DegenerateInputsGiveAStatusAndNoNaN) {
  using S = TypeParam;
  using V = Vector3<S>;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const S tiny = std::numeric_limits<S>::denorm_min();
  const Tilt<S> sentinel{S(7), S(8)};
  const auto tilt_status = [&](const V& f) {
    Tilt<S> t = sentinel;
    const Status s = tilt_from_specific_force(f, t);
    if (s != Status::ok) EXPECT_TRUE(t.roll == sentinel.roll && t.pitch == sentinel.pitch);
    else EXPECT_TRUE(std::isfinite(t.roll) && std::isfinite(t.pitch));
    return s;
  };
  EXPECT_EQ(tilt_status(V::Zero()), Status::degenerate_vector);
  EXPECT_EQ(tilt_status(V(tiny, 0, 0)), Status::degenerate_vector);
  EXPECT_EQ(tilt_status(V(nan, 0, -9)), Status::non_finite_input);
  EXPECT_EQ(tilt_status(V(0, inf, -9)), Status::non_finite_input);
  EXPECT_EQ(tilt_status(V(S(9.8), 0, 0)), Status::degenerate_vector);  // pitch exactly +90 deg
  EXPECT_EQ(tilt_status(V(S(-9.8), 0, 0)), Status::degenerate_vector); // -90 deg
  const double p = 89.5 * deg;  // inside the 1 deg cone about the vertical
  EXPECT_EQ(tilt_status(V(S(std::sin(p)), S(0), S(-std::cos(p)))), Status::degenerate_vector);
  // A huge and a tiny but normal vector are fine (scaled before the norms).
  EXPECT_EQ(tilt_status(V(0, 0, -std::numeric_limits<S>::max())), Status::ok);
  EXPECT_EQ(tilt_status(V(0, std::numeric_limits<S>::min(), -std::numeric_limits<S>::min())), Status::ok);

  const auto heading_status = [&](const V& m, S roll, S pitch, S decl) {
    S yaw = S(5);
    const Status s = heading_from_magnetic_field(m, roll, pitch, decl, yaw);
    if (s != Status::ok) EXPECT_EQ(yaw, S(5));
    else EXPECT_TRUE(std::isfinite(yaw));
    return s;
  };
  EXPECT_EQ(heading_status(V::Zero(), 0, 0, 0), Status::degenerate_vector);
  EXPECT_EQ(heading_status(V(0, 0, S(0.5)), 0, 0, 0), Status::degenerate_vector);  // field vertical
  EXPECT_EQ(heading_status(V(nan, 0, 0), 0, 0, 0), Status::non_finite_input);
  EXPECT_EQ(heading_status(V(1, 0, 0), nan, 0, 0), Status::non_finite_input);
  EXPECT_EQ(heading_status(V(1, 0, 0), 0, inf, 0), Status::non_finite_input);
  EXPECT_EQ(heading_status(V(1, 0, 0), 0, 0, nan), Status::non_finite_input);
  // Level with the nose at magnetic north, the field is [H, 0, Z]: heading is the declination.
  S yaw = S(0);
  ASSERT_EQ(heading_from_magnetic_field(V(S(0.2), 0, S(0.45)), S(0), S(0), S(0.3), yaw), Status::ok);
  EXPECT_NEAR(double(yaw), 0.3, 1e-6);
  // Nose east (yaw +90 deg): the field, north, is on the body's left (-y).
  ASSERT_EQ(heading_from_magnetic_field(V(0, S(-0.2), S(0.45)), S(0), S(0), S(0), yaw), Status::ok);
  EXPECT_NEAR(double(yaw), pi / 2, 1e-6);
  // At rest level: f = [0, 0, -g] gives roll = pitch = 0; nose down 30 deg: f_x = -g sin(30) ...
  Tilt<S> t;
  ASSERT_EQ(tilt_from_specific_force(V(0, 0, S(-g0)), t), Status::ok);
  EXPECT_EQ(t.roll, S(0));
  EXPECT_EQ(t.pitch, S(0));
  // ... nose up 30 deg: gravity has a -x component in body axes, so f = -g has +x: pitch +30 deg.
  ASSERT_EQ(tilt_from_specific_force(V(S(g0 * 0.5), 0, S(-g0 * std::sqrt(0.75))), t), Status::ok);
  EXPECT_NEAR(double(t.pitch), 30 * deg, 1e-6);
  // Right wing down 20 deg: gravity has a +y component in body axes, f a -y one: roll +20 deg.
  ASSERT_EQ(tilt_from_specific_force(V(0, S(-g0 * std::sin(20 * deg)), S(-g0 * std::cos(20 * deg))), t), Status::ok);
  EXPECT_NEAR(double(t.roll), 20 * deg, 1e-6);
}

}  // namespace
}  // namespace heliest::test

// Conventions of the JPL quaternion, Euler angles, [[.]] and Omega, each against an independent
// construction: Eigen's AngleAxis (an active rotation by Rodrigues' formula), elementary rotation
// matrices, Eigen's cross product, a fine RK4 integration of the kinematics, finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "heliest/math/euler.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/skew.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using heliest::test::Rng;
using heliest::test::Tol;

template <typename Scalar>
class QuaternionTest : public ::testing::Test {
 protected:
  using Q = heliest::Quaternion<Scalar>;
  using V3 = heliest::Vector3<Scalar>;
  using M3 = heliest::Matrix3<Scalar>;
  static double tol() { return 20 * Tol<Scalar>::rel; }
  Rng rng{42};
  Q random_q() { return Q::from_rotation_vector((rng.unit3() * rng.uniform(0, heliest::pi)).cast<Scalar>()); }
};
TYPED_TEST_SUITE(QuaternionTest, heliest::test::Scalars, heliest::test::ScalarNames);

// Active rotation by angle a about unit k: the body frame turned from the navigation frame.
Eigen::Matrix3d active(const Eigen::Vector3d& k, double a) { return Eigen::AngleAxisd(a, k).toRotationMatrix(); }

TYPED_TEST(QuaternionTest, RotationVectorGivesTransposeOfActiveRotation) {
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d k = this->rng.unit3();
    const double a = this->rng.uniform(0, heliest::pi);
    const auto q = TestFixture::Q::from_rotation_vector((k * a).cast<TypeParam>());
    EXPECT_LT(heliest::test::rel_error(q.rotation_matrix(), active(k, a).transpose(), 1.0), this->tol());
    EXPECT_NEAR(q.norm(), 1.0, this->tol());
  }
}

TYPED_TEST(QuaternionTest, ProductComposesLikeMatrices) {
  for (int i = 0; i < 200; ++i) {
    const auto p = this->random_q(), q = this->random_q();
    EXPECT_LT(heliest::test::rel_error((p * q).rotation_matrix(), p.rotation_matrix() * q.rotation_matrix(), 1.0),
              this->tol());
    // Inverse and identity.
    EXPECT_LT(heliest::test::rel_error((p * p.inverse()).coeffs(), TestFixture::Q::identity().coeffs(), 1.0), this->tol());
  }
}

TYPED_TEST(QuaternionTest, MinusQIsTheSameAttitude) {
  for (int i = 0; i < 50; ++i) {
    const auto q = this->random_q();
    const typename TestFixture::Q m(-q.coeffs());
    EXPECT_LT(heliest::test::rel_error(m.rotation_matrix(), q.rotation_matrix(), 1.0), this->tol());
    EXPECT_NEAR(double(q.angle_to(m)), 0.0, 1e-3);
    EXPECT_GE(m.canonical().scalar(), TypeParam(0));
    EXPECT_LT(double(m.small_angle_from(q).norm()), 1e-3);
  }
}

TYPED_TEST(QuaternionTest, RotationMatrixRoundTripIncludingNearPi) {
  std::vector<double> angles = {0.0, 1e-9, 1e-4, 0.5, 2.0, 3.0, heliest::pi - 1e-6, heliest::pi - 1e-9, heliest::pi};
  for (double a : angles) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d k = this->rng.unit3();
      const auto q = TestFixture::Q::from_rotation_vector((k * a).cast<TypeParam>());
      const auto back = TestFixture::Q::from_rotation_matrix(q.rotation_matrix());
      // Same rotation, whichever sign came back.
      EXPECT_LT(heliest::test::rel_error(back.rotation_matrix(), active(k, a).transpose(), 1.0), this->tol())
          << "angle " << a;
      EXPECT_NEAR(double(back.angle_to(q)), 0.0, heliest::test::is_float<TypeParam> ? 2e-3 : 1e-7) << "angle " << a;
    }
  }
}

TYPED_TEST(QuaternionTest, EulerMatchesElementaryRotationsAndRoundTrips) {
  using E = heliest::Euler<TypeParam>;
  for (int i = 0; i < 500; ++i) {
    const double phi = this->rng.uniform(-heliest::pi, heliest::pi), theta = this->rng.uniform(-1.5, 1.5),
                 psi = this->rng.uniform(-heliest::pi, heliest::pi);
    // Section 2: about x by phi, then y by theta, then z by psi: body-to-nav R = Rz Ry Rx.
    const Eigen::Matrix3d R = active(Eigen::Vector3d::UnitZ(), psi) * active(Eigen::Vector3d::UnitY(), theta) *
                              active(Eigen::Vector3d::UnitX(), phi);
    const E e{TypeParam(phi), TypeParam(theta), TypeParam(psi)};
    const auto q = heliest::quaternion_from_euler(e);
    EXPECT_LT(heliest::test::rel_error(q.body_to_nav(), R, 1.0), this->tol());
    const E back = heliest::euler_from_quaternion(q);
    const double t = heliest::test::is_float<TypeParam> ? 2e-5 : 1e-11;
    EXPECT_NEAR(std::remainder(double(back.phi) - phi, heliest::two_pi), 0.0, t);
    EXPECT_NEAR(double(back.theta), theta, t);
    EXPECT_NEAR(std::remainder(double(back.psi) - psi, heliest::two_pi), 0.0, t);
  }
}

TYPED_TEST(QuaternionTest, EulerAtGimbalLockKeepsTheRotation) {
  for (double theta : {heliest::pi / 2, -heliest::pi / 2}) {
    const heliest::Euler<TypeParam> e{TypeParam(0.3), TypeParam(theta), TypeParam(-1.1)};
    const auto q = heliest::quaternion_from_euler(e);
    const auto back = heliest::quaternion_from_euler(heliest::euler_from_quaternion(q));
    EXPECT_NEAR(double(back.angle_to(q)), 0.0, heliest::test::is_float<TypeParam> ? 2e-3 : 1e-7);
  }
}

TYPED_TEST(QuaternionTest, PaperSkewIsMinusCrossProductMatrix) {
  for (int i = 0; i < 50; ++i) {
    const auto a = this->rng.normal3().template cast<TypeParam>().eval();
    const auto b = this->rng.normal3().template cast<TypeParam>().eval();
    // eq. 18: [[a]] b = b x a.
    EXPECT_LT(heliest::test::rel_error(heliest::skew(a) * b, b.cross(a), 1.0), this->tol());
    EXPECT_LT(heliest::test::rel_error(heliest::cross_matrix(a) * b, a.cross(b), 1.0), this->tol());
  }
  const typename TestFixture::V3 q(1, 2, 3);
  const auto S = heliest::skew(q);
  // Entries exactly as printed in eq. 18.
  EXPECT_EQ(S(0, 1), 3); EXPECT_EQ(S(0, 2), -2); EXPECT_EQ(S(1, 0), -3);
  EXPECT_EQ(S(1, 2), 1); EXPECT_EQ(S(2, 0), 2); EXPECT_EQ(S(2, 1), -1);
}

TYPED_TEST(QuaternionTest, OmegaTurnsTheBodyTheWayItsRatesSay) {
  // Integrate qdot = 1/2 Omega(w) q with fine RK4 for a constant body rate and compare with the
  // independently built R(t) = R0 * AngleAxis(|w| t, w/|w|): the body turns about its own axis.
  using Q = typename TestFixture::Q;
  const Eigen::Vector3d w(0.3, -0.7, 1.1);
  const auto q0 = this->random_q();
  Eigen::Vector4d q = q0.coeffs().template cast<double>();
  const double T = 2.0, h = 1e-3;
  const Eigen::Matrix4d Om = heliest::Omega(w);
  for (int i = 0; i < int(T / h + 0.5); ++i) {
    const Eigen::Vector4d k1 = 0.5 * Om * q, k2 = 0.5 * Om * (q + h / 2 * k1), k3 = 0.5 * Om * (q + h / 2 * k2),
                          k4 = 0.5 * Om * (q + h * k3);
    q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Eigen::Matrix3d expected = q0.body_to_nav().template cast<double>() * active(w.normalized(), w.norm() * T);
  const Q qt(q.cast<TypeParam>());
  EXPECT_LT(heliest::test::rel_error(qt.normalized().body_to_nav(), expected, 1.0), 1e-6 + this->tol());
  // Omega(w) q is the JPL product [w, 0] (x) q.
  const Q wq = Q(TypeParam(w.x()), TypeParam(w.y()), TypeParam(w.z()), TypeParam(0)) * q0;
  EXPECT_LT(heliest::test::rel_error(heliest::Omega(w.cast<TypeParam>().eval()) * q0.coeffs(), wq.coeffs(), 1.0), this->tol());
}

TYPED_TEST(QuaternionTest, EulerJacobianMatchesFiniteDifferences) {
  // H of the inclinometer and compass updates: d(euler)/d(delta-theta), q = dq(delta-theta) (x) q_hat.
  for (int i = 0; i < 100; ++i) {
    const heliest::Euler<double> e{this->rng.uniform(-3, 3), this->rng.uniform(-1.3, 1.3), this->rng.uniform(-3, 3)};
    const auto q = heliest::quaternion_from_euler(e);
    Eigen::Matrix3d numeric;
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * h;
      const auto ep = heliest::euler_from_quaternion(heliest::Quaternion<double>::from_rotation_vector(d) * q);
      const auto em = heliest::euler_from_quaternion(heliest::Quaternion<double>::from_rotation_vector(-d) * q);
      numeric.col(j) << std::remainder(ep.phi - em.phi, heliest::two_pi), ep.theta - em.theta,
          std::remainder(ep.psi - em.psi, heliest::two_pi);
      numeric.col(j) /= 2 * h;
    }
    const heliest::Euler<TypeParam> et{TypeParam(e.phi), TypeParam(e.theta), TypeParam(e.psi)};
    EXPECT_LT(heliest::test::rel_error(heliest::euler_jacobian(et), numeric, 1.0),
              heliest::test::is_float<TypeParam> ? 1e-5 : 1e-7);
  }
}

TYPED_TEST(QuaternionTest, WrapPi) {
  for (double a : {0.0, 1.0, -1.0, 3.0, 4.0, -4.0, 7.0, -7.0, 100.0}) {
    const double w = double(heliest::wrap_pi(TypeParam(a)));
    EXPECT_GE(w, -heliest::pi - 1e-6);
    EXPECT_LT(w, heliest::pi + 1e-6);
    EXPECT_NEAR(std::remainder(w - a, heliest::two_pi), 0.0, heliest::test::is_float<TypeParam> ? 1e-5 : 1e-12);
  }
}

}  // namespace
}  // namespace heliest::test

// Typed property suite, quaternion: exp/log round trip, composition against rotation matrices,
// normalisation, at the one edge-case set (support/edge_cases.hpp: zero, 1e-9, both sides of every
// series threshold and of the exponential's and logarithm's switches, near pi), in float and double.
// Oracle: Eigen's AngleAxis in double (Rodrigues' formula; C(q) of a JPL quaternion is the transpose
// of the active rotation).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "heliest/math/quaternion.hpp"
#include "support.hpp"
#include "support/edge_cases.hpp"

namespace heliest::test {
namespace {

template <typename Scalar>
class QuaternionProperties : public ::testing::Test {
 protected:
  using Q = Quaternion<Scalar>;
  using V3 = Vector3<Scalar>;
  static constexpr double eps = std::numeric_limits<Scalar>::epsilon();
  /// Axes: the coordinate axes, a fixed oblique one and a few random ones.
  static std::vector<Eigen::Vector3d> axes() {
    std::vector<Eigen::Vector3d> a = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                      Eigen::Vector3d(1, -2, 3).normalized()};
    Rng rng(11);
    for (int i = 0; i < 4; ++i) a.push_back(rng.unit3());
    return a;
  }
  /// The rotation vector in Scalar, and the oracle's matrix from exactly that vector.
  static V3 vector(const Eigen::Vector3d& axis, double angle) { return (axis * angle).cast<Scalar>(); }
  static Eigen::Matrix3d oracle_C(const V3& v) {
    const Eigen::Vector3d vd = v.template cast<double>();
    const double a = vd.norm();
    if (a == 0) return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(a, vd / a).toRotationMatrix().transpose();
  }
};
TYPED_TEST_SUITE(QuaternionProperties, Scalars, ScalarNames);

TYPED_TEST(QuaternionProperties, ExponentialMatchesRodrigues) {
  using Q = typename TestFixture::Q;
  for (const EdgeCase& c : angle_edge_cases<TypeParam>())
    for (const auto& axis : TestFixture::axes()) {
      const auto v = TestFixture::vector(axis, c.value);
      const Q q = Q::from_rotation_vector(v);
      const double err = (q.rotation_matrix().template cast<double>() - TestFixture::oracle_C(v)).cwiseAbs().maxCoeff();
      EXPECT_LT(err, 8 * TestFixture::eps) << c.name;
      EXPECT_LT(std::fabs(double(q.norm()) - 1.0), 2 * TestFixture::eps) << c.name;
    }
}

TYPED_TEST(QuaternionProperties, LogarithmInvertsExponential) {
  using Q = typename TestFixture::Q;
  for (const EdgeCase& c : angle_edge_cases<TypeParam>())
    for (const auto& axis : TestFixture::axes()) {
      const auto v = TestFixture::vector(axis, c.value);
      const auto back = Q::from_rotation_vector(v).rotation_vector();
      // Relative to the angle: a tiny rotation keeps its digits (the series branches), a large one
      // its absolute accuracy.
      const double err = (back - v).template cast<double>().norm();
      EXPECT_LE(err, 8 * TestFixture::eps * double(v.norm())) << c.name << ": " << back.transpose() << " vs "
                                                              << v.transpose();
    }
}

TYPED_TEST(QuaternionProperties, CompositionIsMatrixProduct) {
  using Q = typename TestFixture::Q;
  Rng rng(12);
  for (const EdgeCase& c : angle_edge_cases<TypeParam>())
    for (const auto& axis : TestFixture::axes()) {
      const auto v = TestFixture::vector(axis, c.value);
      const auto w = TestFixture::vector(rng.unit3(), rng.uniform(0, pi));
      // JPL: C(p (x) q) = C(p) C(q), so q is applied first.
      const Eigen::Matrix3d expected = TestFixture::oracle_C(v) * TestFixture::oracle_C(w);
      const Q pq = Q::from_rotation_vector(v) * Q::from_rotation_vector(w);
      EXPECT_LT((pq.rotation_matrix().template cast<double>() - expected).cwiseAbs().maxCoeff(), 16 * TestFixture::eps)
          << c.name;
      // q (x) q^-1 is the identity; the relative rotation of q (x) p to p is q.
      const Q p = Q::from_rotation_vector(v);
      EXPECT_LT((p * p.conjugate()).rotation_vector().template cast<double>().norm(), 8 * TestFixture::eps) << c.name;
      const auto rel = (p * Q::from_rotation_vector(w)).small_angle_from(Q::from_rotation_vector(w));
      EXPECT_LE((rel - v).template cast<double>().norm(), 16 * TestFixture::eps * std::max(1.0, double(v.norm())))
          << c.name;
    }
}

TYPED_TEST(QuaternionProperties, NormalisationKeepsTheRotation) {
  using Q = typename TestFixture::Q;
  using S = TypeParam;
  for (const EdgeCase& c : angle_edge_cases<TypeParam>())
    for (const auto& axis : TestFixture::axes()) {
      const auto v = TestFixture::vector(axis, c.value);
      const Q q = Q::from_rotation_vector(v);
      for (const S k : {S(1e-3), S(0.5), S(1), S(3), S(1e3), S(-2)}) {
        const Q n = Q(Vector4<S>(q.coeffs() * k)).normalized();
        EXPECT_LT(std::fabs(double(n.norm()) - 1.0), 2 * TestFixture::eps) << c.name << " x" << k;
        EXPECT_LT((n.rotation_matrix().template cast<double>() - TestFixture::oracle_C(v)).cwiseAbs().maxCoeff(),
                  16 * TestFixture::eps)
            << c.name << " x" << k;
        const Q canon = n.canonical();
        EXPECT_GE(canon.scalar(), S(0));
        EXPECT_LT((canon.rotation_matrix() - n.rotation_matrix()).cwiseAbs().maxCoeff(), S(2 * TestFixture::eps));
      }
    }
}

}  // namespace
}  // namespace heliest::test

// TRIAD alignment (ins_alignment.hpp, eq. I20), float and double: exact vectors give back the
// attitude they were made from, at any attitude (pitch +-90 deg included), at rest and in flight
// (the specific force with the vehicle's acceleration in it); noise on the second vector leaves the
// first exact; parallel or zero vectors are refused.

#include <gtest/gtest.h>

#include <cmath>

#include "heliest/ins/ins_alignment.hpp"
#include "support.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {

template <typename Scalar>
class InsAlignment : public ::testing::Test {};
TYPED_TEST_SUITE(InsAlignment, Scalars, ScalarNames);

// The attitudes: random ones and the Euler angles' singular and wrapping edges.
std::vector<Eigen::Matrix3d> attitudes() {
  std::vector<Eigen::Matrix3d> out;
  Rng rng(11);
  const auto u = [&rng](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  for (int i = 0; i < 40; ++i) out.push_back(body_to_ned(u(-3.1, 3.1), u(-1.5, 1.5), u(-3.1, 3.1)));
  for (const double pitch : {heliest::pi / 2, -heliest::pi / 2, 0.0})
    for (const double yaw : {0.0, heliest::pi, -2.0}) out.push_back(body_to_ned(0.3, pitch, yaw));
  return out;
}

TYPED_TEST(InsAlignment, ExactVectorsGiveBackTheirAttitudeAtRestAndInFlight) {
  using S = TypeParam;
  const Eigen::Vector3d g(0, 0, 9.79), m_ref(0.21, -0.03, 0.42);
  for (const Eigen::Vector3d& a_nav : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4.0, -2.5, 1.0)}) {
    for (const Eigen::Matrix3d& R : attitudes()) {
      const Eigen::Vector3d f_body = R.transpose() * (a_nav - g), m_body = R.transpose() * m_ref;
      heliest::Quaternion<S> q;
      ASSERT_EQ(heliest::ins::align<S>(f_body.cast<S>(), a_nav.cast<S>(), g.cast<S>(), m_body.cast<S>(),
                                       m_ref.cast<S>(), S(0.02), q),
                heliest::Status::ok);
      const auto truth = heliest::Quaternion<double>::from_rotation_matrix(R.transpose());
      EXPECT_LT(truth.angle_to(q.template cast<double>()), 50 * Tol<S>::rel) << R;
    }
  }
}

TYPED_TEST(InsAlignment, NoiseOnTheFieldLeavesTheTiltExact) {
  using S = TypeParam;
  const Eigen::Vector3d g(0, 0, 9.79), m_ref(0.21, -0.03, 0.42);
  const Eigen::Matrix3d R = body_to_ned(0.4, -0.2, 1.0);
  const Eigen::Vector3d f_body = -R.transpose() * g;
  const Eigen::Vector3d m_body = R.transpose() * m_ref + Eigen::Vector3d(0.05, -0.04, 0.03);
  heliest::Quaternion<S> q;
  ASSERT_EQ(heliest::ins::align<S>(f_body.cast<S>(), Eigen::Vector3d::Zero().cast<S>(), g.cast<S>(),
                                   m_body.cast<S>(), m_ref.cast<S>(), S(0.02), q),
            heliest::Status::ok);
  // The estimated body-down direction is the measured one exactly; the heading takes the noise.
  const Eigen::Vector3d down_est = q.template cast<double>().rotation_matrix() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((down_est - R.transpose() * Eigen::Vector3d::UnitZ()).norm(), 50 * Tol<S>::rel);
  const auto truth = heliest::Quaternion<double>::from_rotation_matrix(R.transpose());
  EXPECT_GT(truth.angle_to(q.template cast<double>()), 1e-3);  // the field's error went somewhere
}

TYPED_TEST(InsAlignment, ParallelZeroOrNonFiniteVectorsAreRefused) {
  using S = TypeParam;
  using V = heliest::Vector3<S>;
  heliest::Quaternion<S> q(S(0.1), S(0.2), S(0.3), S(0.9));
  const auto before = q.coeffs();
  const V g(0, 0, S(9.8));
  EXPECT_EQ(heliest::ins::triad<S>(g, V(0, 0, 1), V(0, 0, -1), V(1, 0, 0), S(0.02), q),
            heliest::Status::degenerate_vector);  // a vertical field
  EXPECT_EQ(heliest::ins::triad<S>(g, V(1, 0, 0), V::Zero(), V(1, 0, 0), S(0.02), q), heliest::Status::degenerate_vector);
  EXPECT_EQ(heliest::ins::triad<S>(g, V(S(0.1), 0, S(9.8)), V(0, 0, -1), V(1, 0, 0), S(0.02), q),
            heliest::Status::degenerate_vector);  // the field within 0.6 deg of the specific force, below 1.1 deg
  const S nan = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(heliest::ins::triad<S>(g, V(nan, 0, 0), V(0, 0, -1), V(1, 0, 0), S(0.02), q), heliest::Status::non_finite_input);
  EXPECT_EQ(q.coeffs(), before);
}

}  // namespace
}  // namespace heliest::test

// Typed property suite, translational filter (float and double):
//  - the GPS update against the Kalman update computed from the prior (H = [I 0] applied by hand, S
//    solved by elimination in long double): the innovation covariance, the correction, the posterior;
//  - the late-fix update (update_gps_delayed) against its definition: the same fix fused on time and
//    the filter then propagated over the delay (a second filter, the same inputs);
//  - the covariance stays symmetric positive definite over a long run with updates.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>


#include "heliest/translation/translation_filter.hpp"
#include "support.hpp"
#include "support/linalg.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {

using Mat6d = Eigen::Matrix<double, 6, 6>;
using Vec6d = Eigen::Matrix<double, 6, 1>;

template <typename Scalar>
class TranslationProperties : public ::testing::Test {};
TYPED_TEST_SUITE(TranslationProperties, Scalars, ScalarNames);

/// A random symmetric positive-definite prior with correlated position and velocity.
Mat6d random_prior(Rng& rng) {
  Mat6d A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = rng.normal();
  return A * A.transpose() * 0.2 + Mat6d::Identity() * 0.05;
}

TYPED_TEST(TranslationProperties, GpsUpdateIsTheKalmanUpdate) {
  using S = TypeParam;
  using V3 = Vector3<S>;
  const double tol = is_float<S> ? 2e-5 : 1e-12;
  Rng rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat6d P0 = random_prior(rng);
    const Eigen::Vector3d r0 = rng.normal3(10), u0 = rng.normal3(2), z = r0 + rng.normal3(0.3);
    const double sigma = 0.07;
    TranslationFilterConfig<S> cfg;
    cfg.gate_gps = S(0);  // no gate: every draw is fused
    TranslationFilter<S> f(cfg);
    ASSERT_EQ(f.initialise(r0.cast<S>(), u0.cast<S>(), P0.cast<S>()), Status::ok);
    const Mat6d P0s = f.covariance().template cast<double>();  // the prior as the filter holds it
    const auto r = f.update_gps(z.cast<S>(), S(sigma));
    ASSERT_EQ(r.status, Status::ok);
    // Oracle: H = [I 0], S = H P H^T + R, K = P H^T S^-1 (elimination, long double), Joseph posterior.
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.leftCols<3>().setIdentity();
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * sigma * sigma;
    const Eigen::Matrix3d Sd = H * P0s * H.transpose() + R;
    const Eigen::Matrix<double, 6, 3> K =
        solve_ld(Sd, Eigen::Matrix<double, 3, 6>(H * P0s)).transpose().cast<double>();  // S, P symmetric
    const Eigen::Vector3d innovation = z - r0.cast<S>().template cast<double>();
    const Vec6d dx = K * innovation;
    const Mat6d IKH = Mat6d::Identity() - K * H, P1 = IKH * P0s * IKH.transpose() + K * R * K.transpose();
    EXPECT_LT(rel_error(r.S, Sd, 1e-3), tol);
    EXPECT_NEAR(double(r.nis), innovation.dot(solve_ld(Sd, innovation).cast<double>()), tol * std::max(1.0, double(r.nis)));
    EXPECT_LT(rel_error(V3(f.position()), (r0.cast<S>().template cast<double>() + dx.head<3>()).eval(), 1.0), tol);
    EXPECT_LT(rel_error(V3(f.velocity()), (u0.cast<S>().template cast<double>() + dx.tail<3>()).eval(), 1.0), tol);
    EXPECT_LT(rel_error(f.covariance(), P1, 1e-3), 10 * tol);
  }
}

TYPED_TEST(TranslationProperties, LateFixEqualsOnTimeFixThenPropagation) {
  using S = TypeParam;
  using V3 = Vector3<S>;
  const double tol = is_float<S> ? 2e-5 : 1e-9;
  Rng rng(22);
  const ConstantAcceleration traj;
  for (int trial = 0; trial < 20; ++trial) {
    const Mat6d P0 = random_prior(rng);
    const Eigen::Vector3d r0 = rng.normal3(10), u0 = rng.normal3(2), z = r0 + rng.normal3(0.3);
    const int steps = 1 + int(rng.uniform() * 30);  // delay 0.01 .. 0.3 s
    TranslationFilterConfig<S> cfg;
    cfg.gate_gps = S(0);
    TranslationFilter<S> on_time(cfg), late(cfg);
    ASSERT_EQ(on_time.initialise(r0.cast<S>(), u0.cast<S>(), P0.cast<S>()), Status::ok);
    ASSERT_EQ(late.initialise(r0.cast<S>(), u0.cast<S>(), P0.cast<S>()), Status::ok);
    const V3 position_at_fix = late.position();
    ASSERT_EQ(on_time.update_gps(z.cast<S>()).status, Status::ok);
    for (int k = 1; k <= steps; ++k) {
      const double t = 0.01 * k;
      const V3 f_b = cast3<S>(traj.specific_force(t));
      const auto C = cast33<S>(traj.attitude(t));
      ASSERT_EQ(on_time.propagate(f_b, C, S(0.01)), Status::ok);
      ASSERT_EQ(late.propagate(f_b, C, S(0.01)), Status::ok);
    }
    const auto r = late.update_gps_delayed(z.cast<S>(), position_at_fix, S(0.01 * steps));
    ASSERT_EQ(r.status, Status::ok);
    EXPECT_LT(rel_error(late.position(), on_time.position(), 1.0), tol) << "delay " << steps;
    EXPECT_LT(rel_error(late.velocity(), on_time.velocity(), 1.0), tol) << "delay " << steps;
    EXPECT_LT(rel_error(late.covariance(), on_time.covariance(), 1e-3), 10 * tol) << "delay " << steps;
  }
}

TYPED_TEST(TranslationProperties, CovarianceStaysSymmetricPositiveDefinite) {
  using S = TypeParam;
  const CoordinatedTurn traj;
  Rng rng(23);
  TranslationFilter<S> f;
  ASSERT_EQ(f.initialise(cast3<S>(traj.position(0)), cast3<S>(traj.velocity(0))), Status::ok);
  for (int k = 1; k <= 20000; ++k) {
    const double t = 0.01 * k;
    const auto C = cast33<S>(traj.attitude(t));
    const Status s = (k % 3) ? f.propagate(cast3<S>(traj.specific_force(t)), C, S(0.01))
                             : f.propagate_increment(cast3<S>(traj.delta_velocity(t - 0.01, t)), C, S(0.01));
    ASSERT_EQ(s, Status::ok);
    if (k % 100 == 0) f.update_gps(cast3<S>(traj.position(t) + rng.normal3(0.07)));
    if (k % 100 == 50) f.update_gps_delayed(cast3<S>(traj.position(t - 0.2) + rng.normal3(0.07)),
                                            f.position() - f.velocity() * S(0.2), S(0.2));
    if (k % 250 == 0 || k == 20000) {
      const auto& P = f.covariance();
      ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), S(0)) << "step " << k;
      ASSERT_TRUE(positive_definite(P)) << "step " << k;
    }
  }
}

}  // namespace
}  // namespace heliest::test

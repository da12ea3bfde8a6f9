// Dead reckoning on noise-free increments from analytic trajectories matches the analytic motion to
// integration error.

#include <gtest/gtest.h>

#include "heliest/estimator/dead_reckoning.hpp"
#include "heliest/translation/translation_filter.hpp"
#include "support.hpp"
#include "flight.hpp"

namespace heliest::test {
namespace {

using heliest::test::Flight;

template <typename S>
std::pair<double, double> run(const Flight& tr, double T, double dt) {
  heliest::TranslationFilterConfig<S> cfg;
  cfg.gravity = S(heliest::g0);
  heliest::DeadReckoning<S> dr(cfg);
  EXPECT_EQ(dr.initialise(tr.attitude(0).cast<S>(), tr.position(0).cast<S>(), tr.velocity(0).cast<S>()),
            heliest::Status::ok);
  const int n = int(T / dt + 0.5);
  for (int k = 1; k <= n; ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    EXPECT_EQ(dr.propagate_increment(tr.delta_theta(t0, t1).cast<S>(), tr.delta_velocity(t0, t1).cast<S>(), S(dt)),
              heliest::Status::ok);
  }
  const double pos = (dr.position().template cast<double>() - tr.position(T)).norm();
  const double att = dr.quaternion().template cast<double>().angle_to(tr.attitude(T));
  return {pos, att};
}

template <typename S>
class DeadReckoningTest : public ::testing::Test {};
TYPED_TEST_SUITE(DeadReckoningTest, heliest::test::Scalars, heliest::test::ScalarNames);

TYPED_TEST(DeadReckoningTest, ConstantAccelerationIsExact) {
  Flight tr;
  tr.V = 0, tr.Om = 0, tr.climb = 0, tr.roll_amp = 0, tr.pitch_amp = 0, tr.roll0 = 0.1, tr.yaw0 = 0.4;
  tr.a0 = Eigen::Vector3d(0.5, -0.3, 0.1);
  const auto [pos, att] = run<TypeParam>(tr, 60.0, 0.01);
  // 900 m travelled; without rotation the integration is exact up to rounding.
  EXPECT_LT(pos, heliest::test::is_float<TypeParam> ? 0.5 : 1e-7) << "position error " << pos << " m";
  EXPECT_LT(att, heliest::test::is_float<TypeParam> ? 1e-4 : 1e-10);
}

TEST(DeadReckoningTest, CoordinatedTurnWithRollingAndPitchingConvergesAtSecondOrder) {
  // 20 m/s turn at 0.1 rad/s, climbing, with roll and pitch oscillating: position error after 60 s
  // (1.2 km flown) from integration alone, and its decrease with the step.
  Flight tr;
  const auto [p1, a1] = run<double>(tr, 60.0, 0.02);
  const auto [p2, a2] = run<double>(tr, 60.0, 0.01);
  std::printf("dead reckoning, 60 s turn: position error %.3g m (dt 0.02), %.3g m (dt 0.01); attitude %.3g, %.3g rad\n",
              p1, p2, a1, a2);
  EXPECT_LT(p2, 0.05);
  EXPECT_LT(a2, 1e-5);
  EXPECT_GT(std::log2(p1 / p2), 1.7);
}

TEST(DeadReckoningTest, FloatTurnStaysClose) {
  Flight tr;
  const auto [p, a] = run<float>(tr, 60.0, 0.01);
  EXPECT_LT(p, 1.0);
  EXPECT_LT(a, 1e-3);
}

TEST(DeadReckoningTest, NeedsNoTranslationFilter) {
  // Only the nominal integration: a config the translational filter refuses (no GPS noise, so no
  // steady state to solve) does not stop dead reckoning, which uses its gravity and dt limits only.
  heliest::TranslationFilterConfig<double> cfg;
  cfg.sigma_gps = -1;
  EXPECT_EQ(heliest::TranslationFilter<double>(cfg).config_status(), heliest::Status::bad_noise);
  Flight tr;
  tr.V = 0, tr.Om = 0, tr.climb = 0, tr.roll_amp = 0, tr.pitch_amp = 0;
  tr.a0 = Eigen::Vector3d(0.2, 0, 0);
  cfg.gravity = heliest::g0;
  heliest::DeadReckoning<double> dr(cfg);
  ASSERT_EQ(dr.initialise(tr.attitude(0), tr.position(0), tr.velocity(0)), heliest::Status::ok);
  for (int k = 1; k <= 100; ++k) {
    const double t0 = (k - 1) * 0.01, t1 = k * 0.01;
    ASSERT_EQ(dr.propagate_increment(tr.delta_theta(t0, t1), tr.delta_velocity(t0, t1), 0.01), heliest::Status::ok);
  }
  EXPECT_LT((dr.position() - tr.position(1.0)).norm(), 1e-9);  // 0.1 m travelled from the acceleration
  // Its own settings are validated in the constructor.
  EXPECT_EQ(dr.config_status(), heliest::Status::ok);
  cfg.max_dt = cfg.min_dt;
  heliest::DeadReckoning<double> bad(cfg);
  EXPECT_EQ(bad.config_status(), heliest::Status::bad_noise);
  EXPECT_EQ(bad.initialise(tr.attitude(0)), heliest::Status::bad_noise);
}

}  // namespace
}  // namespace heliest::test

// Consistency of the composed filters over a Monte Carlo on the analytic turn with the paper's noise
// figures: the time-averaged NEES of each filter's 6 error states inside the 95 % chi-square
// interval of the run average.

#include <gtest/gtest.h>

#include "heliest/common/chi_square.hpp"
#include "heliest/estimator/estimator.hpp"
#include "raw_feed.hpp"
#include "sensor_feed.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using heliest::test::SensorFeed;

struct Nees {
  double attitude = 0, translation = 0;
  double rms_attitude = 0, rms_position = 0, rms_velocity = 0;
};

template <typename S>
Nees monte_carlo(int runs, double seconds, heliest::EstimatorConfig<S> cfg) {
  const double sigma_b0 = 0.1 * heliest::pi / 180, s_att0 = 0.01, s_pos0 = 0.1, s_vel0 = 0.1;
  cfg.translation.gravity = S(heliest::g0);
  cfg.attitude.initial_sigma_attitude = S(s_att0);
  cfg.attitude.initial_sigma_bias = S(sigma_b0);
  cfg.translation.initial_sigma_position = S(s_pos0);
  cfg.translation.initial_sigma_velocity = S(s_vel0);
  cfg.attitude.gate_inclinometer = cfg.attitude.gate_compass = S(0);
  cfg.translation.gate_gps = S(0);
  double na = 0, nt = 0, ea = 0, ep = 0, ev = 0;
  long count = 0;
  for (int run = 0; run < runs; ++run) {
    heliest::test::Rng init(5000 + run);
    SensorFeed feed(100 + run, init.normal3() * sigma_b0);
    heliest::Estimator<S> est(cfg);
    const auto q0 = heliest::Quaternion<double>::from_rotation_vector(init.normal3() * s_att0) * feed.tr.attitude(0);
    est.initialise(q0.cast<S>(), (feed.tr.position(0) + init.normal3() * s_pos0).template cast<S>(),
                   (feed.tr.velocity(0) + init.normal3() * s_vel0).template cast<S>());
    const int n = int(seconds / feed.dt + 0.5);
    for (int k = 1; k <= n; ++k) {
      const double t = k * feed.dt;
      est.push(feed.imu<S>(k));
      if (k % 10 == 0) est.push(feed.inclinometer<S>(t)), est.push(feed.compass<S>(t));
      if (k % 100 == 0) est.push(feed.gps<S>(t));
      const auto& e = est.step(SensorFeed::us(t));
      if (k % 10 == 0 && t > 5.0) {
        const auto& af = est.attitude_filter();
        const auto& tf = est.translation_filter();
        Eigen::Matrix<double, 6, 1> da, dt;
        da.head<3>() = feed.tr.attitude(t).small_angle_from(e.attitude.template cast<double>());
        da.tail<3>() = feed.bias - e.gyro_bias.template cast<double>();
        // delta-r = r_m - r_t (eqs. 1-2): estimate minus truth.
        dt.head<3>() = e.position.template cast<double>() - feed.tr.position(t);
        dt.tail<3>() = e.velocity.template cast<double>() - feed.tr.velocity(t);
        na += da.dot(af.covariance().template cast<double>().ldlt().solve(da));
        nt += dt.dot(tf.covariance().template cast<double>().ldlt().solve(dt));
        ea += da.head<3>().squaredNorm() / 3;
        ep += dt.head<3>().squaredNorm() / 3;
        ev += dt.tail<3>().squaredNorm() / 3;
        ++count;
      }
    }
  }
  return {na / count, nt / count, std::sqrt(ea / count), std::sqrt(ep / count), std::sqrt(ev / count)};
}

TEST(EstimatorConsistency, BothFiltersNeesInsideChiSquareBounds) {
  const int runs = 50;
  const Nees n = monte_carlo<double>(runs, 60.0, heliest::EstimatorConfig<double>());
  const double lo = heliest::chi_square_quantile(0.025, 6 * runs) / runs;
  const double hi = heliest::chi_square_quantile(0.975, 6 * runs) / runs;
  std::printf("ANEES attitude %.3f, translation %.3f in [%.3f, %.3f]; RMS attitude %.4f deg, position %.4f m, velocity %.4f m/s\n",
              n.attitude, n.translation, lo, hi, n.rms_attitude * 180 / heliest::pi, n.rms_position, n.rms_velocity);
  EXPECT_GT(n.attitude, lo);
  EXPECT_LT(n.attitude, hi);
  EXPECT_GT(n.translation, lo);
  EXPECT_LT(n.translation, hi);
}

// The attitude filter's consistency with the raw vector updates: accelerometer windows and
// magnetometer samples (raw_feed.hpp: gravity and a known field turned by the truth's closed-form
// attitude, white noise), the Estimator aligning itself from them. The sensors' sigmas are the
// feed's own: a window of 10 accelerometer samples of 0.3 m/s^2 is 0.3 / sqrt(10) / g0 in direction,
// a field sample of 0.002 G per axis against 0.2 G horizontal 0.01 rad of heading. The weights that
// follow the disturbance cannot tell noise from a disturbance and inflate a little (they may only
// make it conservative); the bound with teeth is the upper one, and the ANEES must stay above a
// quarter of the lower one (sigmas four times too large fail it).
TEST(EstimatorConsistency, AttitudeNeesWithTheVectorUpdates) {
  const int runs = 20;
  double nees = 0;
  long count = 0;
  for (int run = 0; run < runs; ++run) {
    RawFeed rf(300 + run);
    EstimatorConfig<double> c = raw_feed_config();
    c.sigma_accelerometer_tilt = 0.3 / std::sqrt(10.0) / g0;
    c.sigma_magnetometer_heading = 0.01;
    Estimator<double> est(c);
    for (int k = 1; k <= 3000; ++k) {  // 30 s
      const double t = k * rf.feed.dt;
      est.push(rf.feed.imu<double>(k));
      est.push(rf.accelerometer(t));
      if (k % 2 == 0) est.push(rf.magnetometer(t));
      const auto& e = est.step(SensorFeed::us(t));
      if (k % 10 == 0 && t > 10.0) {
        Eigen::Matrix<double, 6, 1> d;
        d.head<3>() = rf.feed.tr.attitude(t).small_angle_from(e.attitude);
        d.tail<3>() = rf.feed.bias - e.gyro_bias;
        nees += d.dot(est.attitude_filter().covariance().ldlt().solve(d));
        ++count;
      }
    }
    EXPECT_EQ(est.estimate().attitude_realignments, 0u);
  }
  const double anees = nees / count;
  const double lo = chi_square_quantile(0.025, 6 * runs) / runs, hi = chi_square_quantile(0.975, 6 * runs) / runs;
  std::printf("  ANEES attitude with the vector updates %.3f (chi-square 95 %%: [%.3f, %.3f])\n", anees, lo, hi);
  EXPECT_LT(anees, hi);
  EXPECT_GT(anees, lo / 4);
}

}  // namespace
}  // namespace heliest::test

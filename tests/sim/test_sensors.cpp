// Sensor statistics against the configured noise (statistical bounds), Allan-deviation slopes, the
// pendulous inclinometer against the analytic direction of gravity, IMU increments against a
// quadrature of the true rate.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "heliest_sim/scenario.hpp"

namespace heliest_sim {
namespace {

// Gyro rate samples of a body at rest: (1 / dt) delta-theta per interval.
std::vector<double> static_gyro_x(const SensorConfig& c, std::uint64_t seed, long n) {
  SensorSuite s(c, seed);
  SensorTruth t;
  std::vector<SensorSample> out;
  std::vector<double> rates;
  rates.reserve(static_cast<std::size_t>(n));
  const double dt = 1.0 / c.imu_rate;
  for (long k = 0; static_cast<long>(rates.size()) < n; ++k) {
    t.t = k * dt;
    out.clear();
    s.sample(t, out);
    for (const auto& o : out) {
      if (const auto* imu = std::get_if<ImuSample>(&o)) rates.push_back(imu->rate().x());
    }
  }
  return rates;
}

// Overlapping Allan deviation at cluster size m of rate samples y spaced dt.
double allan(const std::vector<double>& y, double dt, long m) {
  std::vector<double> theta(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) theta[i + 1] = theta[i] + y[i] * dt;
  const long n = static_cast<long>(theta.size());
  double sum = 0;
  long count = 0;
  for (long k = 0; k + 2 * m < n; ++k) {
    const double d = theta[k + 2 * m] - 2 * theta[k + m] + theta[k];
    sum += d * d;
    ++count;
  }
  const double tau = m * dt;
  return std::sqrt(sum / (2.0 * tau * tau * count));
}

// Least-squares slope of log(sigma) against log(tau) over cluster sizes ms.
double allan_slope(const std::vector<double>& y, double dt, const std::vector<long>& ms) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (long m : ms) {
    const double x = std::log(m * dt), v = std::log(allan(y, dt, m));
    sx += x;
    sy += v;
    sxx += x * x;
    sxy += x * v;
  }
  const double n = static_cast<double>(ms.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Sensors, GyroWhiteNoiseMatchesSigmaR) {
  SensorConfig c;
  c.sigma_w = 0;
  const std::vector<double> y = static_gyro_x(c, 11, 400000);
  double m2 = 0;
  for (double v : y) m2 += v * v;
  const double sd = std::sqrt(m2 / y.size());
  const double expected = c.sigma_r * std::sqrt(c.imu_rate);
  EXPECT_NEAR(sd / expected, 1.0, 0.01);  // 4e5 samples: 1-sigma relative error 0.11 %
  const double dt = 1.0 / c.imu_rate;
  const double slope = allan_slope(y, dt, {1, 2, 5, 10, 20, 50, 100});
  std::printf("gyro white noise: Allan slope %.4f (expected -0.5), sigma_A(1 s) / sigma_r = %.4f\n", slope,
              allan(y, dt, 100) / c.sigma_r);
  EXPECT_NEAR(slope, -0.5, 0.05);                          // 10 %
  EXPECT_NEAR(allan(y, dt, 100) / c.sigma_r, 1.0, 0.10);   // sigma_A(tau) = sigma_r / sqrt(tau)
}

TEST(Sensors, GyroRateRandomWalkMatchesSigmaW) {
  SensorConfig c;
  c.sigma_r = 0;
  c.imu_rate = 10.0;  // longer intervals: the random walk needs long records, not fine ones
  const std::vector<double> y = static_gyro_x(c, 12, 2000000);  // 2e5 s
  const double dt = 1.0 / c.imu_rate;
  const double slope = allan_slope(y, dt, {30, 100, 300, 1000, 3000});
  // sigma_A(tau) = sigma_w sqrt(tau / 3): at tau = 3 s it equals sigma_w.
  const double level = allan(y, dt, 30) / c.sigma_w;
  std::printf("gyro rate random walk: Allan slope %.4f (expected +0.5), sigma_A(3 s) / sigma_w = %.4f\n", slope,
              level);
  EXPECT_NEAR(slope, 0.5, 0.05);
  EXPECT_NEAR(level, 1.0, 0.10);
}

TEST(Sensors, AccelerometerCompassInclinometerGpsNoise) {
  SensorConfig c;
  c.sigma_w = 0;
  c.sigma_r = 0;
  SensorSuite s(c, 5);
  SensorTruth t;
  std::vector<SensorSample> out;
  double fa = 0, roll = 0, yaw = 0, gps = 0;
  long nf = 0, ni = 0, nc = 0, ng = 0;
  for (long k = 0; k <= 2000000; ++k) {  // 2000 s at 1 kHz
    t.t = k * 1e-3;
    out.clear();
    s.sample(t, out);
    for (const auto& o : out) {
      if (const auto* imu = std::get_if<ImuSample>(&o)) {
        fa += imu->specific_force().squaredNorm();
        nf += 3;
      } else if (const auto* inc = std::get_if<InclinometerSample>(&o)) {
        roll += inc->roll * inc->roll + inc->pitch * inc->pitch;
        ni += 2;
      } else if (const auto* cp = std::get_if<CompassSample>(&o)) {
        yaw += cp->yaw * cp->yaw;
        ++nc;
      } else if (const auto* g = std::get_if<GpsSample>(&o)) {
        gps += g->position.squaredNorm();
        ng += 3;
      }
    }
  }
  EXPECT_NEAR(std::sqrt(fa / nf) / (c.sigma_q * std::sqrt(c.imu_rate)), 1.0, 0.01);
  EXPECT_NEAR(std::sqrt(roll / ni) / c.sigma_attitude, 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(yaw / nc) / c.sigma_attitude, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(gps / ng) / c.sigma_gps, 1.0, 0.05);  // 6000 values
}

TEST(Sensors, PendulousInclinometerSensesTheSpecificForce) {
  SensorConfig c;
  c.sigma_attitude = 0;
  c.inclinometer_mode = InclinometerMode::kPendulous;
  SensorSuite s(c, 1);
  SensorTruth t;
  const Euler e{-0.4, 0.25, 1.0};
  t.state.q_nb = quaternion_from_euler(e);
  // At rest the accelerometers read f_b = C_bn (0 - g_n): the pendulum finds the true roll/pitch.
  t.specific_force = t.state.q_nb.toRotationMatrix().transpose() * Vec3(0, 0, -heliest::g0);
  std::vector<SensorSample> out;
  s.sample(t, out);
  const auto* inc = std::get_if<InclinometerSample>(&out.front());
  ASSERT_NE(inc, nullptr);
  EXPECT_NEAR(inc->roll, e.phi, 1e-12);
  EXPECT_NEAR(inc->pitch, e.theta, 1e-12);
  // A 3 m/s^2 forward acceleration tilts the apparent vertical: pitch reads atan2(3, g) more.
  SensorSuite s2(c, 1);
  SensorTruth level;
  level.specific_force = Vec3(3.0, 0, -heliest::g0);
  out.clear();
  s2.sample(level, out);
  EXPECT_NEAR(std::get<InclinometerSample>(out.front()).pitch, std::atan2(3.0, heliest::g0), 1e-12);
}

TEST(Sensors, ImuIncrementsIntegrateTheTrueMotion) {
  // Noise off: each delta-theta equals the integral of the true body rate over its interval,
  // checked by Simpson's rule on the 1 kHz truth (an independent quadrature).
  const Model m;
  ScenarioConfig c;
  c.sensors.sigma_r = c.sensors.sigma_w = c.sensors.sigma_q = 0;
  c.dt = 1e-3;  // a 1 kHz truth for the quadrature (the default step is 500 Hz)
  c.log_rate = 1000;
  c.duration = 2.5;
  std::vector<Vec3> rate;
  std::vector<ImuSample> imu;
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) { rate.push_back(s.truth.w_b); });
  r.on_sample([&](const SensorSample& s) {
    if (const auto* i = std::get_if<ImuSample>(&s)) imu.push_back(*i);
  });
  ASSERT_TRUE(r.run().ok);
  double worst = 0;
  for (const ImuSample& s : imu) {
    const long k1 = std::lround(s.t_valid * 1000), k0 = k1 - 10;
    Vec3 simpson = Vec3::Zero();
    for (long k = k0; k < k1; k += 2) simpson += (rate[k] + 4 * rate[k + 1] + rate[k + 2]) * (1e-3 / 3);
    worst = std::max(worst, (s.delta_theta - simpson).norm());
  }
  EXPECT_LT(worst, 1e-7);  // rad; rates reach 0.5 rad/s, increments ~5e-3 rad
  EXPECT_EQ(imu.size(), 250u);
}

TEST(Sensors, GpsVelocityIsTheDerivativeOfThePosition) {
  // Noise off: each fix's velocity equals the central difference of the true position around the
  // fix (the position the simulator integrates, 1 ms either side), in a turn at 30 deg of bank.
  const Model m;
  ScenarioConfig c;
  c.sensors.sigma_gps = 0;
  c.sensors.sigma_gps_velocity = 1e-12;  // on, with no noise to speak of
  c.dt = 1e-3;
  c.log_rate = 1000;
  c.duration = 40;
  c.feedback = FeedbackSource::kTruth;
  c.guidance.enabled = true;
  c.guidance.route = Route::kTurn;
  c.guidance.hover_leg = 2;
  c.guidance.cruise_speed = 15;
  c.guidance.acceleration = 1;
  c.guidance.max_tilt = 40 * heliest::deg;  // above the 30 deg bank
  std::vector<Vec3> position;
  std::vector<GpsSample> fixes;
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) { position.push_back(s.truth.p_n); });
  r.on_sample([&](const SensorSample& s) {
    if (const auto* g = std::get_if<GpsSample>(&s)) fixes.push_back(*g);
  });
  const RunSummary run = r.run();
  ASSERT_TRUE(run.ok) << run.message;
  double worst = 0, fastest = 0;
  for (const GpsSample& g : fixes) {
    const long k = std::lround(g.t_valid * 1000);
    if (k < 1 || k + 1 >= static_cast<long>(position.size())) continue;
    ASSERT_EQ(g.velocity_sigma, 1e-12);
    const Vec3 central = (position[k + 1] - position[k - 1]) / 2e-3;
    worst = std::max(worst, (g.velocity - central).norm());
    fastest = std::max(fastest, central.norm());
  }
  EXPECT_GE(fixes.size(), 39u);
  EXPECT_GT(fastest, 14.0);  // the turn was flown
  EXPECT_LT(worst, 1e-5);    // m/s: the difference's own error, |a'| h^2 / 6, is below 1e-6
}

TEST(Sensors, GpsVelocityNoiseHasItsSigmaAndItsOwnStream) {
  SensorConfig with, without;
  with.sigma_gps_velocity = 0.05;
  SensorSuite a(with, 9), b(without, 9);
  SensorTruth t;
  std::vector<SensorSample> sa, sb;
  double sum = 0, sum2 = 0;
  long n = 0;
  for (long k = 0; k <= 400000; ++k) {  // 4000 s at 100 Hz, at rest
    t.t = k * 1e-2;
    sa.clear();
    sb.clear();
    a.sample(t, sa);
    b.sample(t, sb);
    ASSERT_EQ(sa.size(), sb.size());
    for (std::size_t i = 0; i < sa.size(); ++i) {
      if (const auto* g = std::get_if<GpsSample>(&sa[i])) {
        const auto& h = std::get<GpsSample>(sb[i]);
        // The velocity's own stream: the position (and every other sample) as without it.
        ASSERT_EQ(g->position, h.position);
        ASSERT_EQ(h.velocity_sigma, 0.0);
        ASSERT_EQ(g->velocity_sigma, 0.05);
        sum += g->velocity.sum();
        sum2 += g->velocity.squaredNorm();
        n += 3;
      } else if (const auto* imu = std::get_if<ImuSample>(&sa[i])) {
        ASSERT_EQ(imu->delta_theta, std::get<ImuSample>(sb[i]).delta_theta);
        ASSERT_EQ(imu->delta_velocity, std::get<ImuSample>(sb[i]).delta_velocity);
      }
    }
  }
  ASSERT_EQ(n, 3 * 4001);
  // 12 003 values: the mean's sigma is 0.05 / 110, the sd's relative sigma 1 / sqrt(2 n) = 0.65 %.
  EXPECT_LT(std::abs(sum / n), 4 * 0.05 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(std::sqrt(sum2 / n) / 0.05, 1.0, 0.026);
}

}  // namespace
}  // namespace heliest_sim

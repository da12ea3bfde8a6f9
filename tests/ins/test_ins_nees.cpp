// The coupled filter's Monte Carlo NEES (ins_filter.hpp): 12 flights of the banked turn of
// ins_flight.hpp with simulated IMU noise, bias random walks and 5 Hz GPS position and velocity at a
// lever arm; the 15 error states' ANEES inside its chi-square band; with teeth: a filter that
// believes its accelerometers ten times better, or ignores the lever arm, fails the same band.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "heliest/common/chi_square.hpp"
#include "heliest/ins/ins_filter.hpp"
#include "ins_flight.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {


// ---- the Monte Carlo NEES ----------------------------------------------------------------------

struct NeesOptions {
  double filter_sigma_q_scale = 1.0;  ///< the filter's accelerometer noise relative to the truth's
  bool filter_knows_lever_arm = true;
};

// ANEES of the 15 error states over `runs` flights of `duration` s, sampled at 1 Hz after 5 s.
double monte_carlo_anees(int runs, double duration, const NeesOptions& opt) {
  const Flight flight;
  const double dt = 0.01, gps_period = 0.2;
  heliest::InsFilterConfig<double> truth_cfg;  // the noise the simulated sensors have
  truth_cfg.nav = flight.nav;
  truth_cfg.sigma_r = 1e-3;
  truth_cfg.sigma_w = 2e-5;
  truth_cfg.sigma_q = 0.03;
  truth_cfg.sigma_accel_bias = 2e-4;
  truth_cfg.sigma_gps_position = 0.3;
  truth_cfg.sigma_gps_velocity = 0.1;
  truth_cfg.lever_arm = Vector3d(0.6, -0.2, -0.9);
  truth_cfg.initial_sigma_attitude = 0.02;
  truth_cfg.initial_sigma_velocity = 0.2;
  truth_cfg.initial_sigma_position = 0.5;
  truth_cfg.initial_sigma_gyro_bias = 0.005;
  truth_cfg.initial_sigma_accel_bias = 0.05;
  truth_cfg.gate_gps_position = truth_cfg.gate_gps_velocity = 0;  // count every fix
  heliest::InsFilterConfig<double> cfg = truth_cfg;
  cfg.sigma_q *= opt.filter_sigma_q_scale;
  if (!opt.filter_knows_lever_arm) cfg.lever_arm.setZero();

  double sum = 0;
  int count = 0;
  for (int run = 0; run < runs; ++run) {
    Rng rng(500 + run);
    const auto draw3 = [&rng](double s) -> Vector3d { return rng.normal3() * s; };
    Vector3d bg = draw3(truth_cfg.initial_sigma_gyro_bias), ba = draw3(truth_cfg.initial_sigma_accel_bias);
    // The start: truth (-) an error drawn from the initial covariance.
    State x0 = flight.truth(0.0);
    x0.q = (Quatd::from_rotation_vector(-draw3(truth_cfg.initial_sigma_attitude)) * x0.q).normalized();
    x0.v -= draw3(truth_cfg.initial_sigma_velocity);
    x0.p -= draw3(truth_cfg.initial_sigma_position);
    x0.gyro_bias.setZero();  // the bias estimates start at 0; the true biases were drawn above
    x0.accel_bias.setZero();
    heliest::InsFilter<double> filter(cfg);
    EXPECT_EQ(filter.initialise(x0), heliest::Status::ok);
    const int steps = int(std::lround(duration / dt)), per_fix = int(std::lround(gps_period / dt));
    for (int k = 1; k <= steps; ++k) {
      const double t0 = (k - 1) * dt, t1 = k * dt;
      bg += draw3(truth_cfg.sigma_w * std::sqrt(dt));
      ba += draw3(truth_cfg.sigma_accel_bias * std::sqrt(dt));
      const Vector3d dth = flight.dtheta(t0, t1) + bg * dt + draw3(truth_cfg.sigma_r * std::sqrt(dt));
      const Vector3d dvel = flight.dv(t0, t1) + ba * dt + draw3(truth_cfg.sigma_q * std::sqrt(dt));
      EXPECT_EQ(filter.propagate(dth, dvel, dt), heliest::Status::ok);
      if (k % per_fix == 0) {
        const Matrix3d R = flight.attitude(t1);
        const Vector3d w = flight.gyro(t1) - R.transpose() * flight.nav.earth_rate();
        const Vector3d lever = truth_cfg.lever_arm;
        const Vector3d p_ant = flight.position(t1) + R * lever + draw3(truth_cfg.sigma_gps_position);
        const Vector3d v_ant = flight.velocity(t1) + R * w.cross(lever) + draw3(truth_cfg.sigma_gps_velocity);
        filter.update_gps_position(p_ant);
        filter.update_gps_velocity(v_ant);
      }
      if (k % 100 == 0 && t1 >= 5.0) {
        const State truth = flight.truth(t1), &x = filter.state();
        Vec15 e;
        e << truth.q.small_angle_from(x.q), truth.v - x.v, truth.p - x.p, bg - x.gyro_bias, ba - x.accel_bias;
        sum += e.dot(filter.covariance().ldlt().solve(e));
        ++count;
      }
    }
  }
  return sum / count;
}

TEST(InsConsistency, NeesOfTheFifteenStatesInsideItsChiSquareBand) {
  const int runs = 12;
  const double anees = monte_carlo_anees(runs, 40.0, {});
  // The mean of runs x samples NEES values of 15 dof; the samples within a run are correlated, so the
  // band is that of the runs alone (15 runs dof at 99.9 %): wider than the samples' would be.
  const double lo = heliest::chi_square_quantile(0.0005, 15.0 * runs) / runs;
  const double hi = heliest::chi_square_quantile(0.9995, 15.0 * runs) / runs;
  EXPECT_GT(anees, lo);
  EXPECT_LT(anees, hi);
  RecordProperty("anees", std::to_string(anees));
}

TEST(InsConsistency, AFilterBuiltWrongFailsTheSameBand) {
  const int runs = 12;
  const double hi = heliest::chi_square_quantile(0.9995, 15.0 * runs) / runs;
  NeesOptions overconfident;
  overconfident.filter_sigma_q_scale = 0.1;
  const double a1 = monte_carlo_anees(runs, 40.0, overconfident);
  EXPECT_GT(a1, hi);
  NeesOptions no_lever;
  no_lever.filter_knows_lever_arm = false;
  const double a2 = monte_carlo_anees(runs, 40.0, no_lever);
  EXPECT_GT(a2, hi);
  RecordProperty("anees_overconfident", std::to_string(a1));
  RecordProperty("anees_no_lever_arm", std::to_string(a2));
}

}  // namespace
}  // namespace heliest::test

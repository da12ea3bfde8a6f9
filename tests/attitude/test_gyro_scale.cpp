// The gyro scale-factor term of the attitude process noise (AttitudeFilterConfig::sigma_gyro_scale):
// a Monte Carlo of gyros whose scale factors are drawn with that sigma, turned through one radian
// (the term's coherence angle) about a body axis. The oracle is the exact rotation: the attitude
// error of each run against the filter's P, whose mean NEES must lie in the chi-square band; the
// same gyros with the term off must fail it (the white rate noise alone cannot cover an error
// that grows with the angle turned).

#include <gtest/gtest.h>

#include <cmath>

#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/common/chi_square.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

constexpr int kRuns = 300;

/// Mean NEES of the turned axis over kRuns after 1 rad about body axis (run % 3), gyro scale errors drawn with
/// sigma 1 %, the filter told sigma_gyro_scale = told.
double scale_anees(double told) {
  Rng rng(20261220);
  AttitudeFilterConfig<double> c;
  c.sigma_r = 1e-7, c.sigma_w = 0;
  c.initial_sigma_attitude = 1e-6, c.initial_sigma_bias = 1e-9;
  c.sigma_gyro_scale = told;
  const double sigma_scale = 0.01, rate = 2.0, dt = 0.0025;  // 1 rad in 0.5 s, 200 steps
  double sum = 0;
  for (int run = 0; run < kRuns; ++run) {
    AttitudeFilter<double> f(c);
    EXPECT_EQ(f.initialise(Quaternion<double>()), Status::ok);
    const int axis = run % 3;
    const double s = sigma_scale * rng.normal();
    Vector3<double> w = Vector3<double>::Zero();
    w(axis) = rate * (1 + s);  // what the gyro reads; the body turns at `rate`
    for (int k = 0; k < 200; ++k) EXPECT_EQ(f.propagate(w, dt), Status::ok);
    Vector3<double> turn = Vector3<double>::Zero();
    turn(axis) = rate * 200 * dt;
    // The truth, turned exactly about the body axis, against the estimate (q_true = dq (x) q_est).
    const Quaternion<double> truth = Quaternion<double>::from_rotation_vector(turn);
    const Vector3<double> e = truth.small_angle_from(f.quaternion());
    const Eigen::Matrix3d P = f.covariance().topLeftCorner<3, 3>();
    // The error lies along the turned axis (1 dof): its NEES; the others' is rounding against P.
    sum += e(axis) * e(axis) / P(axis, axis);
    const double all = e.dot(P.ldlt().solve(e));
    EXPECT_LT(std::fabs(all - e(axis) * e(axis) / P(axis, axis)), 1e-3) << "run " << run;
  }
  return sum / kRuns;
}

TEST(GyroScaleNoise, ScaleErrorsOverOneRadianAreCoveredByTheTerm) {
  const double lo = chi_square_quantile(0.005, kRuns) / kRuns, hi = chi_square_quantile(0.995, kRuns) / kRuns;
  const double anees = scale_anees(0.01);
  EXPECT_GT(anees, lo) << "ANEES " << anees;
  EXPECT_LT(anees, hi) << "ANEES " << anees;
}

TEST(GyroScaleNoise, WithoutTheTermTheSameGyrosFail) {
  EXPECT_GT(scale_anees(0.0), 100.0);
}

}  // namespace
}  // namespace heliest::test

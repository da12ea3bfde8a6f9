// The coupled filter's late measurements (ins_filter.hpp, eq. I21). The oracle is the same filter
// fed the same fix on time: a fix fused tau seconds late, at the nominal state recorded at its time,
// must leave the state and the covariance where the on-time fix followed by the same IMU steps
// leaves them. Exact (up to the second-order terms of the injection and the closed forms'
// truncation over tau) in steady flight, where every step has the same rate and force; shown to
// have teeth by the same fix fused as if it were on time, which is off by far more than the bound.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "heliest/ins/ins_filter.hpp"
#include "ins_flight.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

using Filter = heliest::InsFilter<double>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

// Straight and level at 12 m/s north-east on the rotating Earth: the body keeps its attitude in the
// tangent frame, so the gyros read the Earth's rate and the accelerometers -g plus the Coriolis term.
struct Cruise {
  heliest::ins::NavFrame<double> nav;
  Matrix3d R = body_to_ned(0.02, -0.03, 0.7);
  Vector3d v{9.0, 8.0, 0.0};
  Cruise() { nav.latitude = 34.0 * heliest::deg; }
  Vector3d p(double t) const { return Vector3d(0, 0, -50) + v * t; }
  Vector3d dtheta(double dt) const { return R.transpose() * nav.earth_rate() * dt; }
  Vector3d dv(double t0, double dt) const {
    return gauss_legendre(t0, t0 + dt, 4, [this](double t) {
      return Vector3d(R.transpose() * (-nav.gravity(p(t)) + 2.0 * nav.earth_rate().cross(v)));
    });
  }
};

struct Pair {
  Filter on_time, late;
};

// Both filters from the same start (an error of about a sigma in every state), propagated alike.
Pair started(const Cruise& c, const heliest::InsFilterConfig<double>& cfg) {
  State x0;
  x0.q = Quatd::from_rotation_vector(Vector3d(0.03, -0.02, 0.04)) * Quatd::from_rotation_matrix(c.R.transpose());
  x0.v = c.v + Vector3d(0.4, -0.3, 0.2);
  x0.p = c.p(0) + Vector3d(1.5, -1.0, 2.0);
  Pair f{Filter(cfg), Filter(cfg)};
  EXPECT_EQ(f.on_time.initialise(x0), heliest::Status::ok);
  EXPECT_EQ(f.late.initialise(x0), heliest::Status::ok);
  return f;
}

// The largest difference of the two filters' states in units of the on-time filter's sigmas, and
// of their covariances relative to the on-time diagonal.
struct Difference {
  double state_sigmas = 0, covariance = 0;
};
Difference difference(const Filter& a, const Filter& b) {
  Vec15 d;
  d << b.state().q.small_angle_from(a.state().q), b.state().v - a.state().v, b.state().p - a.state().p,
      b.state().gyro_bias - a.state().gyro_bias, b.state().accel_bias - a.state().accel_bias;
  const Mat15& Pa = a.covariance();
  Difference out;
  for (int i = 0; i < 15; ++i) {
    out.state_sigmas = std::max(out.state_sigmas, std::fabs(d(i)) / std::sqrt(Pa(i, i)));
    for (int j = 0; j < 15; ++j) {
      const double e = std::fabs(b.covariance()(i, j) - Pa(i, j)) / std::sqrt(Pa(i, i) * Pa(j, j));
      out.covariance = std::max(out.covariance, e);
    }
  }
  return out;
}

TEST(InsLate, AFixFusedLateMatchesTheSameFixOnTime) {
  const Cruise c;
  heliest::InsFilterConfig<double> cfg;
  cfg.nav = c.nav;
  cfg.lever_arm = Vector3d(0.8, 0.1, -1.2);
  cfg.sigma_q = 0.5, cfg.sigma_r = 0.01;  // a MEMS unit's noise: Q_d over the delay is not small
  const double dt = 0.01;
  const int before = 150, delay = 25;  // the fix at 1.5 s arrives 0.25 s late
  for (const bool with_velocity : {false, true}) {
    SCOPED_TRACE(with_velocity ? "position and velocity" : "position");
    Pair f = started(c, cfg);
    double t = 0;
    for (int k = 0; k < before; ++k, t += dt) {
      ASSERT_EQ(f.on_time.propagate(c.dtheta(dt), c.dv(t, dt), dt), heliest::Status::ok);
      ASSERT_EQ(f.late.propagate(c.dtheta(dt), c.dv(t, dt), dt), heliest::Status::ok);
    }
    // The antenna's fix at t (exact: the oracle is the on-time filter, not the truth).
    const Vector3d p_fix = c.p(t) + c.R * cfg.lever_arm, v_fix = c.v;
    const Filter::Epoch at{f.late.state(), 0.0};  // what the step history records for the fix's time
    const auto on = with_velocity ? f.on_time.update_gps_fix(f.on_time.now(), p_fix, v_fix, 0.3, 0.5, 0.1).status
                                  : f.on_time.update_gps_position(f.on_time.now(), p_fix, 0.3, 0.5).status;
    ASSERT_EQ(on, heliest::Status::ok);
    for (int k = 0; k < delay; ++k, t += dt) {
      ASSERT_EQ(f.on_time.propagate(c.dtheta(dt), c.dv(t, dt), dt), heliest::Status::ok);
      ASSERT_EQ(f.late.propagate(c.dtheta(dt), c.dv(t, dt), dt), heliest::Status::ok);
    }
    Filter naive = f.late;  // the late fix taken as if it were now
    const Filter::Epoch late_at{at.x, delay * dt};
    const auto st = with_velocity ? f.late.update_gps_fix(late_at, p_fix, v_fix, 0.3, 0.5, 0.1).status
                                  : f.late.update_gps_position(late_at, p_fix, 0.3, 0.5).status;
    ASSERT_EQ(st, heliest::Status::ok);
    if (with_velocity) naive.update_gps_fix(naive.now(), p_fix, v_fix, 0.3, 0.5, 0.1);
    else naive.update_gps_position(naive.now(), p_fix, 0.3, 0.5);
    // The bounds: what is left is second order in the correction (the injection's, and the
    // linearisation's attitude before and after it: about 0.04 rad at this start), 1.6e-3 of the
    // first-order terms; in sigmas of every state, 0.02, and 1e-3 of the correlations.
    const Difference d = difference(f.on_time, f.late), dn = difference(f.on_time, naive);
    EXPECT_LT(d.state_sigmas, 0.02);
    EXPECT_LT(d.covariance, 1e-3);
    EXPECT_GT(dn.state_sigmas, 50 * 0.02);  // the check has teeth: ignoring the delay fails it
    std::printf("late %s: %.3g sigmas, covariance %.3g; as if on time: %.3g sigmas\n",
                with_velocity ? "fix" : "position", d.state_sigmas, d.covariance, dn.state_sigmas);
  }
}

TEST(InsLate, RefusesATimeItCannotReach) {
  heliest::InsFilter<double> f;
  State x0;
  ASSERT_EQ(f.initialise(x0), heliest::Status::ok);
  const auto P = f.covariance();
  // No step yet: no rate and force to carry a late fix with.
  EXPECT_EQ(f.update_gps_position({x0, 0.1}, Vector3d::Zero(), 0, 0).status, heliest::Status::bad_dt);
  ASSERT_EQ(f.propagate(Vector3d::Zero(), Vector3d(0, 0, -0.098), 0.01), heliest::Status::ok);
  const auto Q = f.covariance();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.update_gps_position({x0, -0.01}, Vector3d::Zero(), 0, 0).status, heliest::Status::bad_dt);
  EXPECT_EQ(f.update_gps_position({x0, nan}, Vector3d::Zero(), 0, 0).status, heliest::Status::bad_dt);
  EXPECT_EQ(f.update_yaw({x0, -1.0}, 0.0, 0.0).status, heliest::Status::bad_dt);
  EXPECT_EQ(f.covariance(), Q);
  EXPECT_NE(P, Q);
  EXPECT_EQ(f.counters().gps_position.invalid, 3u);
}

}  // namespace
}  // namespace heliest::test

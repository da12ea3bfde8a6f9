// The fixed RK4 step is a choice: the trajectories at 500 Hz (the default) and 1 kHz must agree with
// one at 2 kHz (the reference: RK4's truncation error falls as dt^4) to a negligible amount, in the paper's scenario closed loop, noise-free and with noise and the
// estimator in the loop (each sensor's noise stream does not depend on the step).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "heliest_sim/scenario.hpp"

namespace heliest_sim {
namespace {

constexpr double kDeg = heliest::deg;

struct Track {
  std::vector<Vec3> p, att;
};

Track run(double dt, FeedbackSource f, bool noise) {
  const Model m;
  ScenarioConfig c;
  c.dt = dt;
  c.feedback = f;
  if (!noise) c.sensors.sigma_r = c.sensors.sigma_w = c.sensors.sigma_q = 0;
  Track t;
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) {
    t.p.push_back(s.truth.p_n);
    t.att.push_back(Vec3(s.attitude.phi, s.attitude.theta, s.attitude.psi));
  });
  EXPECT_TRUE(r.run().ok);
  return t;
}

// Largest position (m) and attitude (rad) difference between two runs at the log instants.
Eigen::Vector2d difference(const Track& a, const Track& b) {
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  EXPECT_EQ(a.p.size(), b.p.size());
  for (std::size_t i = 0; i < std::min(a.p.size(), b.p.size()); ++i) {
    d(0) = std::max(d(0), (a.p[i] - b.p[i]).norm());
    d(1) = std::max(d(1), (a.att[i] - b.att[i]).cwiseAbs().maxCoeff());
  }
  return d;
}

void check(FeedbackSource f, bool noise) {
  const Track fine = run(0.5e-3, f, noise), k1 = run(1e-3, f, noise), k500 = run(2e-3, f, noise);
  const Eigen::Vector2d d1 = difference(k1, fine), d500 = difference(k500, fine);
  std::printf("%s feedback%s: max difference to 2 kHz: 1 kHz %.2e m %.2e deg, 500 Hz %.2e m %.2e deg\n",
              to_string(f), noise ? " (noise)" : "", d1(0), d1(1) / kDeg, d500(0), d500(1) / kDeg);
  // Negligible against what the runs are for: the sensors' noise (GPS 0.07 m, attitude 0.57 deg)
  // and the estimator's errors (~0.1 m, ~0.2 deg).
  for (const Eigen::Vector2d& d : {d1, d500}) {
    EXPECT_LT(d(0), 1e-3);         // 1 mm
    EXPECT_LT(d(1), 0.01 * kDeg);  // 0.01 deg
  }
}

TEST(StepConvergence, NoiseFreeTruthFeedback) { check(FeedbackSource::kTruth, false); }
TEST(StepConvergence, EstimatorInTheLoop) { check(FeedbackSource::kEstimator, true); }

}  // namespace
}  // namespace heliest_sim

// heliest-sim's estimator settings (ScenarioConfig::estimator, what --config sets) really reach the
// estimator the simulator runs: the same settings given explicitly change nothing, and attitude
// sensors made worthless (sigma 1000 rad) turn the filter's attitude into the gyros' dead
// reckoning (the Kalman gain P / (P + R) ~ 1e-9), which with the default settings it beats.
#include <gtest/gtest.h>

#include "heliest_sim/scenario.hpp"
#include "settings/settings.hpp"

namespace {

using namespace heliest_sim;

RunSummary run(const ScenarioConfig& c) {
  const Model m;
  ScenarioRunner r(m, c);
  return r.run();
}

TEST(SimEstimatorSettings, ExplicitMatchedSettingsChangeNothing) {
  ScenarioConfig c;
  const RunSummary a = run(c);
  c.estimator = estimator_settings(c);
  const RunSummary b = run(c);
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_GT(a.accuracy.filter.attitude.n, 0);
  EXPECT_EQ(a.accuracy.filter.attitude.rms(), b.accuracy.filter.attitude.rms());
  EXPECT_EQ(a.accuracy.filter.position.rms(), b.accuracy.filter.position.rms());
}

TEST(SimEstimatorSettings, WorthlessAttitudeSensorsLeaveDeadReckoning) {
  ScenarioConfig c;
  const RunSummary matched = run(c);
  const heliest::settings::ReadResult file = heliest::settings::read_text(
      "[attitude]\nsigma_inclinometer = 1.0e3\nsigma_compass = 1.0e3\n", "worthless.toml");
  ASSERT_TRUE(file.ok());
  c.estimator = file.settings.estimator;
  const RunSummary worthless = run(c);
  ASSERT_TRUE(matched.ok && worthless.ok);
  const double dr = worthless.accuracy.dead_reckoning.attitude.rms().norm();
  const double filter = worthless.accuracy.filter.attitude.rms().norm();
  ASSERT_GT(dr, 0);
  EXPECT_NEAR(filter, dr, 1e-3 * dr) << "the file's sigmas did not reach the estimator";
  // With the matched settings the aiding does its work: well below dead reckoning.
  EXPECT_LT(matched.accuracy.filter.attitude.rms().norm(), 0.5 * matched.accuracy.dead_reckoning.attitude.rms().norm());
}

TEST(SimEstimatorSettings, InvalidSettingsRefusedByTheScenario) {
  ScenarioConfig c;
  c.estimator = heliest::EstimatorConfig<double>();
  c.estimator->max_imu_gap_us = 0;
  EXPECT_NE(validate(c).find("estimator settings"), std::string::npos);
  EXPECT_FALSE(run(c).ok);
}

}  // namespace

// Closed loop: with noise-free truth feedback the controller tracks the paper's commands; the
// linearisation about hover has the damping signs and orders of magnitude of a helicopter (Lynx
// reference); equal seeds give byte-identical output; bad scenarios are refused with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "heliest_sim/cli.hpp"
#include "heliest_sim/csv.hpp"
#include "heliest_sim/linearise.hpp"
#include "heliest_sim/scenario.hpp"

namespace heliest_sim {
namespace {

constexpr double kDeg = heliest::deg;

TEST(ClosedLoop, TruthFeedbackTracksThePapersCommands) {
  const Model m;
  ScenarioConfig c;
  c.sensors.sigma_r = c.sensors.sigma_w = c.sensors.sigma_q = 0;
  Vec4 final_y = Vec4::Zero();
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) {
    final_y = Vec4(s.attitude.theta, s.attitude.phi, s.attitude.psi, -s.truth.p_n.z());
  });
  const RunSummary s = r.run();
  ASSERT_TRUE(s.ok) << s.message;
  std::printf("truth feedback: steady errors theta %.4f phi %.4f psi %.4f deg, h %.4f m; max speed %.1f m/s\n",
              s.max_steady_error(0) / kDeg, s.max_steady_error(1) / kDeg, s.max_steady_error(2) / kDeg,
              s.max_steady_error(3), s.max_speed);
  EXPECT_LT(s.max_steady_error(0), 0.5 * kDeg);
  EXPECT_LT(s.max_steady_error(1), 0.5 * kDeg);
  EXPECT_LT(s.max_steady_error(2), 0.5 * kDeg);
  EXPECT_LT(s.max_steady_error(3), 1.0);
  // The commands themselves (the oracle), at the end of the run.
  EXPECT_NEAR(final_y(0), 20 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR(final_y(1), -30 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR(final_y(2), 0.0, 0.5 * kDeg);
  EXPECT_NEAR(final_y(3), 0.0, 1.0);
}

TEST(Linearisation, HoverDampingSignsAndMagnitudesAgainstLynx) {
  const Model m;
  const TrimResult t = trim(m, TrimRequest{});
  ASSERT_TRUE(t.ok);
  const Linearisation l = linearise(m, t);
  using L = Linearisation;
  const double lp = l.a(L::kP, L::kP), mq = l.a(L::kQ, L::kQ), nr = l.a(L::kR, L::kR);
  std::printf("hover: Lp %.3f /s (Lynx -11.57), Mq %.3f /s (Lynx -2.00), Nr %.3f /s (Lynx -0.735)\n", lp, mq, nr);
  // Same signs; magnitudes within an order of magnitude (a different aircraft: articulated A109
  // rotor vs the Lynx's hingeless one, whose hub stiffness gives it more roll and pitch damping).
  for (auto [mine, lynx] : {std::pair{lp, -11.57}, std::pair{mq, -2.00}, std::pair{nr, -0.735}}) {
    EXPECT_LT(mine, 0.0);
    EXPECT_GT(mine / lynx, 0.1);
    EXPECT_LT(mine / lynx, 10.0);
  }
  // The finite-difference Jacobian predicts the nonlinear response to a small rate perturbation.
  StateVector x = t.state;
  x(10) += 1e-3;  // p
  const StateVector dx = m.derivative(x, t.controls);
  EXPECT_NEAR(dx(10), lp * 1e-3, 1e-8);
}

std::string run_csv(std::uint64_t seed) {
  const Model m;
  ScenarioConfig c;
  c.seed = seed;
  c.duration = 3.0;
  c.feedback = FeedbackSource::kSensors;  // noise reaches the controller and the motion
  std::string out = timeseries_header() + samples_header();
  ScenarioRunner r(m, c);
  r.on_record([&](const StepRecord& s) { out += timeseries_row(s); });
  r.on_sample([&](const SensorSample& s) { out += samples_row(s); });
  EXPECT_TRUE(r.run().ok);
  return out;
}

TEST(Determinism, SameSeedGivesByteIdenticalOutput) {
  const std::string a = run_csv(42), b = run_csv(42), c = run_csv(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Scenario, ImpossibleScenariosAreRefused) {
  const Model m;
  ScenarioConfig c;
  c.sensors.gps_rate = -1;
  RunSummary s = ScenarioRunner(m, c).run();
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("gps-rate"), std::string::npos) << s.message;
  c = ScenarioConfig{};
  c.sensors.imu_rate = 300;  // does not divide 1 kHz
  s = ScenarioRunner(m, c).run();
  EXPECT_NE(s.message.find("imu-rate"), std::string::npos) << s.message;
  c = ScenarioConfig{};
  c.phi_cmd = 80 * kDeg;
  EXPECT_FALSE(ScenarioRunner(m, c).run().ok);
}

TEST(Cli, BadFlagsAndScenarioLinesNameTheProblem) {
  CliOptions o;
  std::string err;
  EXPECT_FALSE(parse_cli({"--no-such-flag", "1"}, o, err));
  EXPECT_NE(err.find("no-such-flag"), std::string::npos);
  EXPECT_FALSE(parse_cli({"--duration"}, o, err));
  EXPECT_NE(err.find("--duration"), std::string::npos) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  EXPECT_FALSE(parse_cli({"--seed", "-3"}, o, err));
  EXPECT_NE(err.find("--seed"), std::string::npos) << err;
  EXPECT_FALSE(parse_cli({"--duration", "5s"}, o, err));
  EXPECT_NE(err.find("--duration: '5s' is not a number"), std::string::npos) << err;
  EXPECT_FALSE(parse_cli({"--sigma-gps", "nan"}, o, err));
  EXPECT_NE(err.find("--sigma-gps"), std::string::npos) << err;
  EXPECT_FALSE(parse_cli({"stray"}, o, err));
  EXPECT_NE(err.find("stray"), std::string::npos) << err;
  EXPECT_FALSE(parse_cli({"--feedback", "kalman"}, o, err));
  EXPECT_FALSE(parse_cli({"--align", "guess"}, o, err));
  EXPECT_NE(err.find("align"), std::string::npos);
  ASSERT_TRUE(parse_cli({"--duration=2", "--phi-cmd", "-20", "--pendulous", "--gyro-bias", "0.1,0,-0.1"}, o, err))
      << err;
  EXPECT_EQ(o.scenario.duration, 2.0);
  EXPECT_NEAR(o.scenario.phi_cmd, -20 * kDeg, 1e-15);
  EXPECT_EQ(o.scenario.sensors.inclinometer_mode, InclinometerMode::kPendulous);
  EXPECT_NEAR(o.scenario.sensors.gyro_initial_bias.x(), 0.1 * kDeg, 1e-15);
  EXPECT_FALSE(parse_cli({"--scenario", "/nonexistent/scenario.txt"}, o, err));
  EXPECT_NE(err.find("cannot open"), std::string::npos);
}

// Options apply in the order given: a scenario file overrides the flags before it, and the flags
// after it override the file; each value is the one the text says (oracle: the texts themselves).
TEST(Cli, OptionsApplyInTheOrderGiven) {
  const std::string path = testing::TempDir() + "order_scenario.txt";
  {
    std::ofstream f(path);
    f << "# a comment\nduration = 7   # trailing comment\nseed = 11\npendulous\ntheta-cmd = 10\n";
  }
  CliOptions o;
  std::string err;
  ASSERT_TRUE(parse_cli({"--duration", "2", "--seed=3", "--scenario", path, "--seed", "4", "--origin", "10,20,30",
                         "--out", "x.csv", "--interface=vcan1", "--trim", "12.5"},
                        o, err))
      << err;
  EXPECT_EQ(o.scenario.duration, 7.0);  // the file's, over the earlier flag
  EXPECT_EQ(o.scenario.seed, 4u);       // the later flag's, over the file
  EXPECT_EQ(o.scenario.theta_cmd, 10 * kDeg);
  EXPECT_EQ(o.scenario.sensors.inclinometer_mode, InclinometerMode::kPendulous);
  EXPECT_EQ(o.origin_deg[0], 10.0);
  EXPECT_EQ(o.origin_deg[2], 30.0);
  EXPECT_EQ(o.out, "x.csv");
  EXPECT_EQ(o.capture_interface, "vcan1");
  ASSERT_TRUE(o.trim_speed.has_value());
  EXPECT_EQ(*o.trim_speed, 12.5);
  EXPECT_FALSE(o.help);
  // The same key twice on the command line: the last one counts, as it would in a file.
  CliOptions twice;
  ASSERT_TRUE(parse_cli({"--duration", "2", "--duration", "3"}, twice, err)) << err;
  EXPECT_EQ(twice.scenario.duration, 3.0);
  // A scenario file may not name another scenario, and a bare key must be a switch.
  {
    std::ofstream f(path);
    f << "duration\n";
  }
  CliOptions bad;
  EXPECT_FALSE(parse_cli({"--scenario", path}, bad, err));
  EXPECT_NE(err.find(":1: expected 'key = value'"), std::string::npos) << err;
  std::remove(path.c_str());
  CliOptions help;
  ASSERT_TRUE(parse_cli({"--help"}, help, err)) << err;
  EXPECT_TRUE(help.help);
}

// --help names every option of the table (and the scenario file's keys are the same names).
TEST(Cli, HelpListsEveryOption) {
  std::ostringstream os;
  print_usage(os);
  const std::string h = os.str();
  for (const char* flag : {"--scenario", "--trim", "--duration", "--dt", "--seed", "--feedback", "--align", "--theta-cmd",
                           "--phi-cmd", "--psi-cmd", "--h-cmd", "--step-start", "--step-duration", "--control-rate",
                           "--log-rate", "--imu-rate", "--inclinometer-rate", "--compass-rate", "--gps-rate",
                           "--gps-latency", "--sigma-r", "--sigma-w", "--gyro-bias", "--sigma-q", "--sigma-attitude",
                           "--sigma-gps", "--sigma-gps-velocity", "--pendulous", "--tilt-aid", "--align-in-flight", "--guidance",
                           "--hover-leg", "--cruise-leg", "--cruise-speed",
                           "--fault", "--can-drop", "--can-corrupt", "--can-fault-seed", "--out", "--samples",
                           "--capture", "--capture-raw", "--origin", "--interface"}) {
    EXPECT_NE(h.find(flag), std::string::npos) << flag;
    if (std::string(flag) == "--scenario") continue;  // the one flag a scenario file cannot hold
    std::string err;
    CliOptions o;
    apply_option(flag + 2, "", o, err);
    EXPECT_EQ(err.find("unknown option"), std::string::npos) << flag << " is not a scenario-file key";
  }
}

}  // namespace
}  // namespace heliest_sim

// heliest-sim's fault injection (faults.hpp). Oracles: the same seed's fault-free run (with truth
// feedback the flight does not depend on the sensors, so every sample outside a fault must be
// bit-identical and every one inside must differ exactly as specified), and, for the library's
// Estimator running beside it, its invariants, flags and counters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "heliest/estimator/integrity.hpp"
#include "heliest_sim/cli.hpp"
#include "heliest_sim/estimator_observer.hpp"
#include "heliest_sim/faults.hpp"
#include "heliest_sim/scenario.hpp"

namespace heliest_sim {
namespace {

constexpr double kDeg = heliest::deg;

// ---- specs -------------------------------------------------------------------------------

TEST(FaultSpec, ValidSpecsParse) {
  Fault f;
  std::string err;
  ASSERT_TRUE(parse_fault("outage:gps:10:70", f, err)) << err;
  EXPECT_EQ(f.kind, FaultKind::kOutage);
  EXPECT_EQ(f.sensor, FaultSensor::kGps);
  EXPECT_EQ(f.start, 10);
  EXPECT_EQ(f.end, 70);
  ASSERT_TRUE(parse_fault("spike:compass:3.5:20", f, err)) << err;
  EXPECT_EQ(f.kind, FaultKind::kSpike);
  EXPECT_NEAR(f.size, 20 * kDeg, 1e-15);
  ASSERT_TRUE(parse_fault("spike:gps:2:30", f, err)) << err;
  EXPECT_EQ(f.size, 30);  // metres, not degrees
  ASSERT_TRUE(parse_fault("bias:gyro:1:0.5,0,-0.25", f, err)) << err;
  EXPECT_NEAR(f.bias.x(), 0.5 * kDeg, 1e-15);
  EXPECT_NEAR(f.bias.z(), -0.25 * kDeg, 1e-15);
  ASSERT_TRUE(parse_fault("stuck:inclinometer:1:2", f, err)) << err;
  EXPECT_EQ(f.sensor, FaultSensor::kInclinometer);
}

TEST(FaultSpec, MalformedSpecsSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"outage:gps:10", "4 fields"},
      {"melt:gps:1:2", "unknown kind 'melt'"},
      {"outage:lidar:1:2", "unknown sensor 'lidar'"},
      {"outage:gps:5:3", "end must be after start"},
      {"outage:gps:-1:3", "time '-1'"},
      {"spike:compass:x:5", "time 'x'"},
      {"spike:compass:1:big", "size 'big'"},
      {"bias:compass:1:1,2,3", "for the gyro"},
      {"bias:gyro:1:1,2", "bias '1,2'"},
      {"stuck:gps:1:nan", "end 'nan'"},
  };
  for (const auto& [spec, says] : cases) {
    Fault f;
    std::string err;
    EXPECT_FALSE(parse_fault(spec, f, err)) << spec;
    EXPECT_NE(err.find(says), std::string::npos) << spec << " -> " << err;
    EXPECT_NE(err.find(spec), std::string::npos) << err;  // names the spec
  }
  double p = 0;
  std::string err;
  EXPECT_FALSE(parse_probability("1.5", p, err));
  EXPECT_FALSE(parse_probability("-0.1", p, err));
  EXPECT_TRUE(parse_probability("0.25", p, err));
  EXPECT_EQ(p, 0.25);
}

TEST(FaultSpec, FlagsAndScenarioLinesAccumulate) {
  const std::string path = testing::TempDir() + "faults_scenario.txt";
  {
    std::ofstream f(path);
    f << "duration = 3\nfault = outage:gps:1:2\nfault = spike:compass:1:10\ncan-drop = 0.1\n";
  }
  CliOptions o;
  std::string err;
  ASSERT_TRUE(parse_cli({"--scenario", path, "--fault", "bias:gyro:1:1,0,0", "--can-corrupt", "0.2", "--can-fault-seed",
                         "7"},
                        o, err))
      << err;
  const FaultPlan& p = o.scenario.faults;
  ASSERT_EQ(p.faults.size(), 3u);
  EXPECT_EQ(p.faults[0].kind, FaultKind::kOutage);
  EXPECT_EQ(p.faults[2].kind, FaultKind::kBiasJump);
  EXPECT_EQ(p.can.drop, 0.1);
  EXPECT_EQ(p.can.corrupt, 0.2);
  EXPECT_EQ(p.can.seed, 7u);
  {
    std::ofstream f(path);
    f << "duration = 3\n\nfault = outage:gps:1\n";
  }
  CliOptions bad;
  EXPECT_FALSE(parse_cli({"--scenario", path}, bad, err));
  EXPECT_NE(err.find(":3: --fault: fault 'outage:gps:1'"), std::string::npos) << err;  // file, line, option, spec
  EXPECT_FALSE(parse_cli({"--can-drop", "2"}, bad, err));
  EXPECT_NE(err.find("--can-drop"), std::string::npos) << err;
  std::remove(path.c_str());
}

// ---- injection against the fault-free run ----------------------------------------------

struct Recorded {
  std::vector<SensorSample> samples;
  std::vector<double> t;
  std::vector<heliest::Estimate<double>> est;  // the library's estimate at each log instant
  std::vector<Vec3> att_err, pos_err;          // its errors against the truth
  std::vector<bool> healthy;                   // invariants at each log instant
  RunSummary summary;
};

ScenarioConfig hover(double duration) {
  ScenarioConfig c;
  c.duration = duration;
  c.theta_cmd = c.phi_cmd = 0;  // hover: the model stays valid for as long as wanted
  c.log_rate = 10;
  c.seed = 4;
  return c;
}

Recorded record(const ScenarioConfig& c) {
  Recorded out;
  const Model m;
  ScenarioRunner r(m, c);
  r.on_sample([&](const SensorSample& s) { out.samples.push_back(s); });
  r.on_record([&](const StepRecord& s) {
    if (!s.library) return;
    const heliest::Estimate<double>& e = *s.library;
    out.t.push_back(s.t);
    out.est.push_back(e);
    out.att_err.push_back(jpl_quaternion(s.truth.q_nb).small_angle_from(e.attitude));
    out.pos_err.push_back(e.position - s.truth.p_n);
    const bool unit = std::abs(e.attitude.norm() - 1) < 1e-12;
    const bool finite = e.attitude.coeffs().allFinite() && e.position.allFinite() && e.velocity.allFinite() &&
                        e.attitude_variance.allFinite() && e.translation_variance.allFinite() &&
                        (e.attitude_variance.array() > 0).all() && (e.translation_variance.array() > 0).all();
    out.healthy.push_back(unit && finite);
  });
  out.summary = r.run();
  return out;
}

Fault spec(const std::string& s) {
  Fault f;
  std::string err;
  EXPECT_TRUE(parse_fault(s, f, err)) << err;
  return f;
}

template <class T>
std::vector<T> of(const std::vector<SensorSample>& all) {
  std::vector<T> v;
  for (const SensorSample& s : all) {
    if (const T* p = std::get_if<T>(&s)) v.push_back(*p);
  }
  return v;
}

TEST(FaultInjection, EachFaultChangesExactlyWhatItSays) {
  const ScenarioConfig clean_cfg = hover(6);
  const Recorded clean = record(clean_cfg);
  ASSERT_TRUE(clean.summary.ok) << clean.summary.message;
  ScenarioConfig c = clean_cfg;
  c.faults.faults = {spec("outage:gps:2:4"), spec("spike:compass:1.05:30"), spec("stuck:inclinometer:3:4"),
                     spec("bias:gyro:2.005:1,0,0"), spec("outage:imu:5:5.1")};
  const Recorded f = record(c);
  ASSERT_TRUE(f.summary.ok) << f.summary.message;

  const auto g0 = of<GpsSample>(clean.samples), g1 = of<GpsSample>(f.samples);
  EXPECT_EQ(g0.size() - g1.size(), 2u);  // fixes at 2 and 3 s
  for (const auto& g : g1) {
    EXPECT_FALSE(g.t_valid >= 2 && g.t_valid < 4);
    for (const auto& h : g0) {
      if (h.t_valid == g.t_valid) {
        EXPECT_EQ(h.position, g.position);
      }
    }
  }
  const auto c0 = of<CompassSample>(clean.samples), c1 = of<CompassSample>(f.samples);
  ASSERT_EQ(c0.size(), c1.size());
  int spiked = 0;
  for (std::size_t i = 0; i < c0.size(); ++i) {
    if (c0[i].yaw == c1[i].yaw) continue;
    ++spiked;
    EXPECT_NEAR(c0[i].t_valid, 1.1, 1e-9);  // the first sample at or after 1.05 s
    EXPECT_NEAR(heliest::wrap_pi(c1[i].yaw - c0[i].yaw), 30 * kDeg, 1e-12);
  }
  EXPECT_EQ(spiked, 1);
  const auto i0 = of<InclinometerSample>(clean.samples), i1 = of<InclinometerSample>(f.samples);
  ASSERT_EQ(i0.size(), i1.size());
  const InclinometerSample* first = nullptr;
  for (std::size_t i = 0; i < i0.size(); ++i) {
    const bool inside = i1[i].t_valid >= 3 - 1e-9 && i1[i].t_valid < 4 - 1e-9;
    if (!inside) {
      EXPECT_EQ(i0[i].roll, i1[i].roll);
      continue;
    }
    if (!first) first = &i1[i];
    EXPECT_EQ(i1[i].roll, first->roll);
    EXPECT_EQ(i1[i].pitch, first->pitch);
  }
  const auto m0 = of<ImuSample>(clean.samples), m1 = of<ImuSample>(f.samples);
  EXPECT_EQ(m0.size() - m1.size(), 10u);  // 5.00 .. 5.09 s lost
  std::size_t j = 0;
  for (const auto& s : m1) {
    while (m0[j].t_valid < s.t_valid - 1e-9) ++j;
    // Bias step at 2.005 s: the increment ending at 2.01 s carries half an interval of it.
    const double after = std::max(0.0, s.t_valid - std::max(2.005, s.t_valid - s.dt));
    EXPECT_NEAR(s.delta_theta.x() - m0[j].delta_theta.x(), 1 * kDeg * after, 1e-12) << s.t_valid;
    EXPECT_EQ(s.delta_theta.y(), m0[j].delta_theta.y());
    EXPECT_EQ(s.delta_velocity, m0[j].delta_velocity);
  }
}

// ---- the Estimator beside the faulted sensors --------------------------------------------

// Fraction of log instants (where the filter navigates and t >= from) with an attitude or position
// error beyond 3 sigma of the filter's own variance, per axis.
double beyond_3sigma(const Recorded& r, double from, double to = 1e9) {
  long n = 0, over = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < from || r.t[i] >= to || r.est[i].mode != heliest::EstimatorMode::navigating) continue;
    for (int a = 0; a < 3; ++a) {
      over += std::abs(r.att_err[i](a)) > 3 * std::sqrt(r.est[i].attitude_variance(a));
      over += std::abs(r.pos_err[i](a)) > 3 * std::sqrt(r.est[i].translation_variance(a));
      n += 2;
    }
  }
  return n ? double(over) / double(n) : 1.0;
}

bool all_healthy(const Recorded& r) {
  for (bool h : r.healthy) {
    if (!h) return false;
  }
  return !r.healthy.empty();
}

// GPS out for 60 s in hover: the filter coasts, flags the timeout, and the first fix back is fused
// (not gated). Errors outside the outage stay inside 3 sigma as often as in the clean run (+1 %).
TEST(FaultInjection, EstimatorCoastsThroughAGpsOutage) {
  const Recorded clean = record(hover(90));
  ScenarioConfig c = hover(90);
  c.faults.faults = {spec("outage:gps:20:80")};
  const Recorded f = record(c);
  ASSERT_TRUE(f.summary.ok) << f.summary.message;
  EXPECT_TRUE(all_healthy(f));
  bool timed_out = false;
  std::uint32_t gated_before = 0;
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    if (f.t[i] > 30 && f.t[i] < 80) timed_out |= (f.est[i].flags_now & heliest::flag_gps_timeout) != 0;
    if (std::abs(f.t[i] - 79.9) < 1e-6) gated_before = f.est[i].gps.gated;
  }
  const auto& last = f.est.back();
  EXPECT_TRUE(timed_out);
  EXPECT_EQ(last.gps.gated, gated_before);  // the first fix back and the ones after passed the gate
  EXPECT_EQ(last.gps.failures, 0u);
  EXPECT_EQ(last.flags_now & heliest::flag_gps_timeout, 0u);
  // Outside the outage and 5 s of recovery. (During it the simulator's attitude errors tilt
  // gravity into the accelerometers by more than sigma_q covers: reported, not bounded.)
  const double fc = beyond_3sigma(clean, 2), ff = (beyond_3sigma(f, 2, 20) + beyond_3sigma(f, 85)) / 2;
  double worst = 0;
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    if (f.t[i] < 20 || f.t[i] >= 80) continue;
    for (int a = 0; a < 3; ++a) worst = std::max(worst, std::abs(f.pos_err[i](a)) / std::sqrt(f.est[i].translation_variance(a)));
  }
  std::printf("GPS outage 60 s in the simulator: beyond 3 sigma outside it %.2f %% (clean run %.2f %%), during it: "
              "%.2f %%, worst |position error| / sigma %.1f\n",
              100 * ff, 100 * fc, 100 * beyond_3sigma(f, 20, 80), worst);
  EXPECT_LE(ff, fc + 0.01);
}

// A 25 m GPS spike and 20 deg compass spikes: gated and counted, nothing else changes.
TEST(FaultInjection, EstimatorGatesSpikes) {
  ScenarioConfig c = hover(30);
  c.faults.faults = {spec("spike:gps:10:25"), spec("spike:compass:12:20"), spec("spike:compass:15:-20"),
                     spec("spike:inclinometer:18:15")};
  const Recorded clean = record(hover(30));
  const Recorded f = record(c);
  ASSERT_TRUE(f.summary.ok);
  EXPECT_TRUE(all_healthy(f));
  const auto& e = f.est.back();
  const auto& e0 = clean.est.back();
  EXPECT_EQ(e.gps.gated - e0.gps.gated, 1u);
  EXPECT_EQ(e.compass.gated - e0.compass.gated, 2u);
  EXPECT_EQ(e.inclinometer.gated - e0.inclinometer.gated, 1u);
  EXPECT_EQ(e.gps.failures + e.compass.failures + e.inclinometer.failures, 0u);
  EXPECT_LE(beyond_3sigma(f, 2), beyond_3sigma(clean, 2) + 0.01);
}

// A stuck inclinometer during the paper's manoeuvre (roll to -30 deg): its innovations grow, it is
// gated and marked failed within the manoeuvre, and recovers within 1 s once it follows again.
TEST(FaultInjection, EstimatorIsolatesAStuckInclinometer) {
  ScenarioConfig c;  // the paper's scenario, 5 s
  c.log_rate = 100;
  c.seed = 4;
  c.faults.faults = {spec("stuck:inclinometer:0.4:3.5")};
  const Recorded f = record(c);
  ASSERT_TRUE(f.summary.ok) << f.summary.message;
  EXPECT_TRUE(all_healthy(f));
  double failed_at = -1, back_at = -1;
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    const bool failed = f.est[i].flags_now & heliest::flag_inclinometer_failed;
    if (failed && failed_at < 0) failed_at = f.t[i];
    if (failed_at > 0 && !failed && back_at < 0) back_at = f.t[i];
  }
  std::printf("stuck inclinometer 0.4-3.5 s: failed at %.2f s, back at %.2f s, gated %u\n", failed_at, back_at,
              f.est.back().inclinometer.gated);
  EXPECT_GT(failed_at, 0.4);
  EXPECT_LT(failed_at, 2.0);  // within the roll step (0.5-2 s)
  EXPECT_GE(back_at, 3.5);
  EXPECT_LE(back_at, 4.5);
  EXPECT_GE(f.est.back().inclinometer.failures, 1u);
  EXPECT_EQ(f.est.back().inclinometer.recoveries, f.est.back().inclinometer.failures);
}

// A gyro bias step of 0.5 deg/s: the bias estimate follows it (the simulator's gyro_bias truth
// includes the step), within 0.05 deg/s 40 s later; no NaN, no re-initialisation.
TEST(FaultInjection, EstimatorLearnsAGyroBiasJump) {
  ScenarioConfig c = hover(60);
  c.faults.faults = {spec("bias:gyro:10:0.5,0,0")};
  const Model m;
  ScenarioRunner r(m, c);
  double err_end = 0;
  r.on_record([&](const StepRecord& s) {
    if (s.library && s.t > 50) err_end = std::max(err_end, std::abs(s.library->gyro_bias.x() - s.gyro_bias.x()));
  });
  const RunSummary sum = r.run();
  ASSERT_TRUE(sum.ok) << sum.message;
  std::printf("gyro bias jump 0.5 deg/s at 10 s: |bias error| after 50 s %.4f deg/s\n", err_end / kDeg);
  EXPECT_LT(err_end, 0.05 * kDeg);
}

// Dropped and corrupted frames in a capture (text-level, as heliest-sim --capture writes them).
// The coupled mode re-initialised in the coordinated turn (30 deg of bank at 20 m/s) by a 0.5 s IMU
// outage, with a pendulous tilt sensor (in the turn it reads the bank as level) and fixes with
// velocity; the A109 flies on the truth, the Estimator beside it aligns again from its sensors. With
// the alignment in flight (eqs. I22-I23) the coupled filter restarts from GPS velocity; without it,
// from the tilt sensor's attitude, off by the bank.
TEST(FaultInjection, AnImuOutageInTheTurnRealignsFromGpsVelocity) {
  const auto fly = [](bool align_in_flight) {
    ScenarioConfig c;
    c.guidance.enabled = true;
    c.guidance.route = Route::kTurn;
    c.guidance.hover_leg = 10, c.guidance.cruise_speed = 20, c.guidance.acceleration = 1.0;
    c.guidance.max_tilt = 40 * kDeg;
    c.duration = 75;
    c.log_rate = 10;
    c.seed = 7;
    c.filter = heliest::FilterMode::coupled;
    c.align_in_flight = align_in_flight;
    c.sensors.inclinometer_mode = InclinometerMode::kPendulous;
    c.sensors.sigma_gps_velocity = 0.05;
    c.faults.faults = {spec("outage:imu:55:55.5")};
    const Recorded r = record(c);
    EXPECT_TRUE(r.summary.ok) << r.summary.message;
    double worst_after = 0;  // from 10 s after the restart
    for (std::size_t i = 0; i < r.t.size(); ++i)
      if (r.t[i] >= 65.5) worst_after = std::max(worst_after, r.att_err[i].norm());
    return std::make_pair(worst_after, r.est.back());
  };
  const auto [on, e_on] = fly(true);
  const auto [off, e_off] = fly(false);
  std::printf("IMU outage in the turn, pendulous tilt sensor: the coupled filter from 10 s after the restart at worst "
              "%.3f deg off aligned in flight, %.2f deg from the tilt sensor\n", on / kDeg, off / kDeg);
  EXPECT_EQ(e_on.reinitialisations, 1u);
  EXPECT_EQ(e_on.in_flight_alignments, 1u);  // the restart's; the first start, in the hover, agreed
  EXPECT_EQ(e_off.in_flight_alignments, 0u);
  EXPECT_EQ(e_on.mode, heliest::EstimatorMode::navigating);
  EXPECT_LT(on, 1 * kDeg);
  EXPECT_GT(off, 5 * kDeg);
}

TEST(CanFaults, DropsAndFlipsAreCountedAndSeeded) {
  // A synthetic candump log: only the framing the injector reads matters (FD lines; word 3 = N = 4
  // data words, so 10 + 8 + 2 = 20 message bytes padded to a 24-byte frame).
  std::string log;
  for (int i = 0; i < 4000; ++i) {
    char line[160];
    // bytes: FF 81 | ID | N = 4 | flags | header checksum | 8 data bytes | data checksum | 4 padding
    std::snprintf(line, sizeof line,
                  "(1700000000.%06d) can0 109##1FF81A00F0400008000000000%02X%02X%02X%02X0000000000000000\n",
                  i, i & 0xFF, (i >> 8) & 0xFF, 0x11, 0x22);
    log += line;
  }
  CanFaults cf;
  cf.drop = 0.05;
  cf.corrupt = 0.1;
  cf.seed = 3;
  CanFaultCounts n;
  const std::string out = apply_can_faults(log, cf, n);
  EXPECT_EQ(n.frames, 4000);
  // Binomial bounds, 5 standard deviations.
  const auto near = [](long k, double p, long trials) {
    return std::abs(double(k) - p * double(trials)) < 5 * std::sqrt(p * (1 - p) * double(trials));
  };
  EXPECT_TRUE(near(n.dropped, 0.05, 4000)) << n.dropped;
  EXPECT_TRUE(near(n.corrupted, 0.1 * 0.95, 4000)) << n.corrupted;
  // Lines out = frames - dropped; corrupted lines differ from their original in exactly one bit,
  // inside the 20 message bytes, never in the padding.
  std::vector<std::string> in_lines, out_lines;
  for (std::size_t p = 0, e; (e = log.find('\n', p)) != std::string::npos; p = e + 1) in_lines.push_back(log.substr(p, e - p));
  for (std::size_t p = 0, e; (e = out.find('\n', p)) != std::string::npos; p = e + 1) out_lines.push_back(out.substr(p, e - p));
  ASSERT_EQ(long(out_lines.size()), 4000 - n.dropped);
  long flipped = 0;
  std::size_t k = 0;
  for (const std::string& o : out_lines) {
    while (in_lines[k].substr(0, 26) != o.substr(0, 26)) ++k;  // same timestamp
    const std::string& i = in_lines[k];
    ASSERT_EQ(i.size(), o.size());
    int bits = 0;
    for (std::size_t c = 0; c < i.size(); ++c) {
      if (i[c] == o[c]) continue;
      const int a = std::stoi(std::string(1, i[c]), nullptr, 16), b = std::stoi(std::string(1, o[c]), nullptr, 16);
      bits += __builtin_popcount(unsigned(a ^ b));
      EXPECT_LT(c, i.find("##") + 3 + 2 * 20);
    }
    EXPECT_LE(bits, 1);
    flipped += bits;
    ++k;
  }
  EXPECT_EQ(flipped, n.corrupted);
  // Seeded: the same seed repeats, another differs.
  CanFaultCounts n2, n3;
  EXPECT_EQ(apply_can_faults(log, cf, n2), out);
  cf.seed = 4;
  EXPECT_NE(apply_can_faults(log, cf, n3), out);
}

}  // namespace
}  // namespace heliest_sim

// heliest-sim --capture-raw end to end: the same run (same seed) captured with the paper's angles and
// with raw sensors. Oracles: the angles recovered from the raw vectors by hand (tilt from the
// accelerometer, tilt-compensated heading) equal the angle messages of the default capture within
// the codec's resolution; the field has the stated strength and dip; each fix has the simulated
// receiver's sigma as its accuracy; heliest-run reads the raw capture and counts every raw input;
// the GPS velocity travels with its fix.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "can/message_source.hpp"
#include "can/sensor_csv.hpp"
#include "heliest/common/constants.hpp"
#include "support/text.hpp"

namespace {

using namespace heliest;

const std::string kSim = HELIEST_SIM_BIN;
const std::string kRun = HELIEST_RUN_BIN;
const std::string kCan = HELIEST_CAN_BIN;
const std::string kDir = ::testing::TempDir() + "sim_raw_" + std::to_string(getpid()) + "_";

int run(const std::string& cmd, std::string* err = nullptr) {
  const std::string path = kDir + "stderr.txt";
  const int st = std::system((cmd + " 2>" + path).c_str());
  if (err) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::vector<io::Sample> read_capture(const std::string& path) {
  std::string why;
  auto src = io::open_capture(path, &why);
  EXPECT_TRUE(src) << why;
  std::vector<io::Sample> out;
  io::Sample s;
  while (src && src->next(s) == io::SourceStatus::kSample) out.push_back(s);
  return out;
}

template <class M>
std::map<TimeUs, M> by_time(const std::vector<io::Sample>& v) {
  std::map<TimeUs, M> m;
  for (const auto& s : v)
    if (const auto* x = std::get_if<M>(&s.message)) m[s.time_us] = *x;
  return m;
}

// The angle between two angles, wrapped.
double angle_diff(double a, double b) { return std::remainder(a - b, 2 * pi); }

TEST(SimRawCapture, RawVectorsGiveBackTheAnglesOfTheSameRun) {
  const std::string a = kDir + "angles.log", b = kDir + "raw.log";
  const std::string common = kSim + " --duration 6 --seed 11 --out /dev/null --capture ";
  ASSERT_EQ(run(common + a), 0);
  ASSERT_EQ(run(common + b + " --capture-raw"), 0);
  const auto sa = read_capture(a), sb = read_capture(b);
  const auto inc = by_time<can::Inclinometers>(sa);
  const auto cmp = by_time<can::CompassYaw>(sa);
  const auto gps = by_time<can::GpsFix>(sa);
  ASSERT_GT(inc.size(), 50U);
  ASSERT_GT(cmp.size(), 50U);
  ASSERT_GE(gps.size(), 5U);
  EXPECT_TRUE(by_time<can::Inclinometers>(sb).empty());  // raw: no angle messages
  EXPECT_TRUE(by_time<can::CompassYaw>(sb).empty());
  EXPECT_EQ(by_time<can::ImuIncrement>(sa).size(), by_time<can::ImuIncrement>(sb).size());

  // Accelerometer: roll = atan2(-f_y, -f_z), pitch = atan2(f_x, hypot(f_y, f_z)), |f| = g0.
  const auto acc = by_time<can::AccelerometerVector>(sb);
  ASSERT_EQ(acc.size(), inc.size());
  for (const auto& [t, m] : inc) {
    ASSERT_TRUE(acc.count(t)) << t;
    const double* f = acc.at(t).specific_force;
    EXPECT_NEAR(std::atan2(-f[1], -f[2]), m.roll, 1e-7) << t;
    EXPECT_NEAR(std::atan2(f[0], std::hypot(f[1], f[2])), m.pitch, 1e-7) << t;
    EXPECT_NEAR(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), g0, 1e-6) << t;
  }

  // Magnetometer, with the tilt of the accelerometer written before it: levelled by that roll and
  // pitch, heading = atan2(-h_y, h_x); the dip = asin(m . down / |m|), down = -f / |f|.
  const auto mag = by_time<can::MagnetometerVector>(sb);
  ASSERT_EQ(mag.size(), cmp.size());
  const can::AccelerometerVector* last_acc = nullptr;
  std::size_t checked = 0;
  for (const auto& s : sb) {
    if (const auto* x = std::get_if<can::AccelerometerVector>(&s.message)) last_acc = x;
    const auto* mv = std::get_if<can::MagnetometerVector>(&s.message);
    if (!mv || !last_acc) continue;
    const double* f = last_acc->specific_force;
    const double roll = std::atan2(-f[1], -f[2]), pitch = std::atan2(f[0], std::hypot(f[1], f[2]));
    const double* m = mv->field;
    // h = Ry(pitch) Rx(roll) m: the field in the level frame turned by the heading.
    const double y1 = std::cos(roll) * m[1] - std::sin(roll) * m[2];
    const double z1 = std::sin(roll) * m[1] + std::cos(roll) * m[2];
    const double hx = std::cos(pitch) * m[0] + std::sin(pitch) * z1;
    const double heading = std::atan2(-y1, hx);
    ASSERT_TRUE(cmp.count(s.time_us)) << s.time_us;
    EXPECT_NEAR(angle_diff(heading, cmp.at(s.time_us).yaw), 0, 1e-6) << s.time_us;
    const double norm_f = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    const double norm_m = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    const double down_dot = -(m[0] * f[0] + m[1] * f[1] + m[2] * f[2]) / norm_f;
    EXPECT_NEAR(std::asin(down_dot / norm_m), 59 * deg, 1e-6) << s.time_us;
    EXPECT_NEAR(norm_m, 0.47, 1e-7) << s.time_us;
    ++checked;
  }
  EXPECT_GT(checked, 50U);

  // GPS: each fix with its accuracy, the simulator's default sigma (0.07 m), at the fix's time.
  const auto accs = by_time<can::GpsAccuracy>(sb);
  const auto fixes = by_time<can::GpsFix>(sb);
  ASSERT_EQ(fixes.size(), gps.size());
  ASSERT_EQ(accs.size(), gps.size());
  const double lsb15 = std::ldexp(1.0, -16);
  for (const auto& [t, x] : accs) {
    EXPECT_TRUE(fixes.count(t)) << t;
    EXPECT_NEAR(x.horizontal, 0.07, lsb15);
    EXPECT_NEAR(x.vertical, 0.07, lsb15);
  }

  // heliest-run takes the raw capture: every raw input converted and counted.
  std::string err;
  EXPECT_EQ(run(kRun + " --log " + b + " --out /dev/null", &err), 0) << err;
  const std::string want = "raw inputs: accelerometer " + std::to_string(inc.size()) + ", magnetometer " +
                           std::to_string(cmp.size());
  EXPECT_NE(err.find(want), std::string::npos) << err;
  EXPECT_NE(err.find("GPS fixes with accuracy " + std::to_string(gps.size()) + ","), std::string::npos) << err;
  EXPECT_NE(err.find("accuracy/velocity without their fix 0"), std::string::npos) << err;

  // The raw capture as a sensor CSV version 2: the same raw rows, each fix's row with its accuracy.
  const std::string csv = kDir + "raw.csv";
  ASSERT_EQ(run(kCan + " decode --log " + b + " --format sensor-csv2 --out " + csv, &err), 0) << err;
  std::ifstream in(csv);
  io::SensorCsvReader reader(in);
  io::SensorRecord r;
  std::size_t n_acc = 0, n_mag = 0, n_fix_acc = 0;
  bool acc_pending = false;
  while (reader.next(r)) {
    n_acc += std::holds_alternative<can::AccelerometerVector>(r.message);
    n_mag += std::holds_alternative<can::MagnetometerVector>(r.message);
    if (const auto* x = std::get_if<can::GpsAccuracy>(&r.message)) {
      EXPECT_NEAR(x->horizontal, 0.07, lsb15);
      acc_pending = true;
    }
    if (std::holds_alternative<can::GpsFix>(r.message)) n_fix_acc += acc_pending, acc_pending = false;
  }
  EXPECT_EQ(reader.malformed_lines(), 0U);
  EXPECT_EQ(n_acc, inc.size());
  EXPECT_EQ(n_mag, cmp.size());
  EXPECT_EQ(n_fix_acc, gps.size());
  EXPECT_EQ(run(kRun + " --csv " + csv + " --out /dev/null", &err), 0) << err;
  EXPECT_NE(err.find(want), std::string::npos) << err;
  EXPECT_NE(err.find("GPS fixes with accuracy " + std::to_string(gps.size()) + ","), std::string::npos) << err;
  std::system(("rm -f " + kDir + "*").c_str());
}

// GPS velocity (heliest-sim --sigma-gps-velocity): each fix of the capture has its 4006 with the same
// time tag, carrying the velocity and sigma of the simulator's own sample (its samples CSV, written
// in decimal: an independent path) within the wire's resolution (F@10: 2^-21 m/s); heliest-run pairs
// every one with its fix. Without the option the capture has no 4006.
TEST(SimRawCapture, GpsVelocityTravelsWithItsFix) {
  const std::string cap = kDir + "vel.log", samples = kDir + "vel_samples.csv", plain = kDir + "plain.log";
  ASSERT_EQ(run(kSim + " --duration 6 --seed 11 --sigma-gps-velocity 0.05 --out /dev/null --samples " + samples +
                " --capture " + cap),
            0);
  ASSERT_EQ(run(kSim + " --duration 6 --seed 11 --out /dev/null --capture " + plain), 0);
  EXPECT_TRUE(by_time<can::GpsVelocity>(read_capture(plain)).empty());
  const auto sv = read_capture(cap);
  const auto fixes = by_time<can::GpsFix>(sv);
  const auto vel = by_time<can::GpsVelocity>(sv);
  ASSERT_GE(fixes.size(), 5U);
  ASSERT_EQ(vel.size(), fixes.size());
  // The samples CSV's gps rows: t_valid (column 1), velocity and its sigma (columns 16-19).
  std::ifstream in(samples);
  std::string line;
  std::size_t matched = 0;
  const double lsb = std::ldexp(1.0, -21);
  while (std::getline(in, line)) {
    if (line.rfind("gps,", 0) != 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 20U) << line;
    const TimeUs t = std::llround(std::stod(f[1]) * 1e6);
    ASSERT_TRUE(vel.count(t)) << t;
    ASSERT_TRUE(fixes.count(t)) << t;
    const can::GpsVelocity& v = vel.at(t);
    EXPECT_NEAR(v.velocity_north, std::stod(f[16]), lsb + 1e-7) << t;
    EXPECT_NEAR(v.velocity_east, std::stod(f[17]), lsb + 1e-7) << t;
    EXPECT_NEAR(v.velocity_down, std::stod(f[18]), lsb + 1e-7) << t;
    EXPECT_NEAR(v.accuracy, 0.05, lsb) << t;
    EXPECT_EQ(std::stod(f[19]), 0.05);
    ++matched;
  }
  EXPECT_EQ(matched, fixes.size());
  std::string err;
  EXPECT_EQ(run(kRun + " --log " + cap + " --out /dev/null", &err), 0) << err;
  EXPECT_NE(err.find("with velocity " + std::to_string(fixes.size()) + ","), std::string::npos) << err;
  EXPECT_NE(err.find("accuracy/velocity without their fix 0"), std::string::npos) << err;
  std::system(("rm -f " + kDir + "vel* " + plain).c_str());
}

// The paper's scenario (a 200 s hover from trim, then the step of section 5) with the raw vector
// updates in the inclinometers' and the compass's place: the capture's accelerometer and
// magnetometer through heliest-run with the library's defaults, aligning itself from them. The
// oracle is the simulator's truth, read back from its own CSV; the goal is the paper's, attitude
// under 0.1 deg RMS per axis, over the report's window (t >= 100 s).
TEST(SimRawCapture, ThePapersScenarioKeepsItsAccuracyThroughTheRawVectors) {
  const std::string cap = kDir + "paper_raw.log", truth = kDir + "paper_truth.csv", est = kDir + "paper_est.csv";
  ASSERT_EQ(run(kSim + " --duration 204.5 --step-start 200 --seed 1 --capture-raw --capture " + cap + " --out " + truth), 0);
  ASSERT_EQ(run(kRun + " --log " + cap + " --out " + est), 0);
  const auto truth_csv = heliest::test::read_csv_table(truth), est_csv = heliest::test::read_csv_table(est);
  // Time and the three angles in each file, by name.
  std::size_t tc[4], ec[4];
  const char* angles[] = {"phi[rad]", "theta[rad]", "psi[rad]"};
  tc[0] = truth_csv.column("t[s]"), ec[0] = est_csv.column("time[s]");
  for (int i = 0; i < 3; ++i) tc[i + 1] = truth_csv.column(angles[i]), ec[i + 1] = est_csv.column(angles[i]);
  for (int i = 0; i < 4; ++i) {
    ASSERT_LT(tc[i], truth_csv.header.size()) << i;
    ASSERT_LT(ec[i], est_csv.header.size()) << i;
  }
  std::map<long, const std::vector<double>*> truth_at;  // ms -> the truth's row
  for (const auto& r : truth_csv.rows) truth_at[std::lround(r.at(tc[0]) * 1000)] = &r;
  double sum[3] = {0, 0, 0};
  long n = 0;
  for (const auto& r : est_csv.rows) {
    const double t = r.at(ec[0]);
    const auto it = truth_at.find(std::lround(t * 1000));
    if (t < 100.0 || it == truth_at.end()) continue;
    for (int i = 0; i < 3; ++i) sum[i] += std::pow(angle_diff(r.at(ec[i + 1]), it->second->at(tc[i + 1])), 2);
    ++n;
  }
  ASSERT_GT(n, 9000);  // 104.5 s of 100 Hz estimates
  const char* axis[] = {"phi", "theta", "psi"};
  for (int i = 0; i < 3; ++i) {
    const double rms = std::sqrt(sum[i] / n) / deg;
    std::printf("  %s RMS %.4f deg over %ld estimates\n", axis[i], rms, n);
    EXPECT_LT(rms, 0.1) << axis[i];
  }
}

}  // namespace

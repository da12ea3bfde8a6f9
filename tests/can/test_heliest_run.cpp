// heliest-run end to end on files: a capture and its sensor CSV give byte-identical estimates, the
// estimate follows the synthetic truth, unusable input gets a message and a non-zero exit, and the
// replay (the change indication): heliest-run on the checked-in captures (tests/can/replay/, IMU at
// 100 and 200 Hz) gives the checked-in output. A failing replay after an intended change:
// tools/update-replay, and the diff goes into review with the change.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include "support/text.hpp"

#include "can/sensor_csv.hpp"

namespace {

const std::string kRun = HELIEST_RUN_BIN;
const std::string kCan = HELIEST_CAN_BIN;
// Per process: ctest runs these tests as separate processes, maybe side by side.
const std::string kDir = ::testing::TempDir() + "heliest_run_" + std::to_string(getpid()) + "_";

struct Result {
  int status;
  std::string err;
};

// Runs a command line with standard error to a file; returns the exit status and that text.
Result run(const std::string& cmd) {
  const std::string err_path = kDir + "stderr.txt";
  const int st = std::system((cmd + " 2>" + err_path).c_str());
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<double> last_row(const std::string& csv_text) {
  std::istringstream in(csv_text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<double> v;
  std::istringstream cells(last);
  std::string c;
  while (std::getline(cells, c, ',')) v.push_back(std::atof(c.c_str()));
  return v;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) v.push_back(line);
  return v;
}


// Integer fields (mode, flags, and numbers printed without a point or exponent) must match
// exactly; other numbers within 1e-9 + 1e-6 |reference| (%.9g prints 9 digits; the margin is for
// another compiler's floating-point contraction, far below any change of behaviour).
bool field_matches(const std::string& got, const std::string& want) {
  if (got == want) return true;
  if (want.find_first_of(".eE") == std::string::npos && want.find("nan") == std::string::npos) return false;
  char* end = nullptr;
  const double g = std::strtod(got.c_str(), &end);
  if (got.empty() || *end) return false;
  const double w = std::strtod(want.c_str(), nullptr);
  return std::abs(g - w) <= 1e-9 + 1e-6 * std::abs(w);
}

class HeliestRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_EQ(run(kCan + " synth --seconds 3 --out " + capture()).status, 0);
  }
  static void TearDownTestSuite() { std::system(("rm -f " + kDir + "*").c_str()); }
  static std::string capture() { return kDir + "capture.log"; }
};

TEST_F(HeliestRun, CaptureAndItsSensorCsvGiveByteIdenticalEstimates) {
  const std::string csv = kDir + "inputs.csv";
  ASSERT_EQ(run(kCan + " decode --log " + capture() + " --format sensor-csv --out " + csv).status, 0);
  const Result a = run(kRun + " --log " + capture() + " --out " + kDir + "est_log.csv");
  const Result b = run(kRun + " --csv " + csv + " --out " + kDir + "est_csv.csv");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const std::string ea = slurp(kDir + "est_log.csv"), eb = slurp(kDir + "est_csv.csv");
  EXPECT_GT(ea.size(), 10000U);
  EXPECT_EQ(ea, eb);
  EXPECT_NE(a.err.find("frames read 378, decoded 378, rejected 0"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("not estimator inputs 3"), std::string::npos) << a.err;  // the 3500s
  EXPECT_NE(b.err.find("rows read 375"), std::string::npos) << b.err;

  // The same capture as a sensor CSV version 2 (dt_s from the time tags, GPS in degrees).
  const std::string csv2 = kDir + "inputs2.csv";
  const Result d = run(kCan + " decode --log " + capture() + " --format sensor-csv2 --out " + csv2);
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.err.find("rows 375, messages without a row 3"), std::string::npos) << d.err;  // the 3500s
  const Result c = run(kRun + " --csv " + csv2 + " --out " + kDir + "est_csv2.csv");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto la = lines_of(ea), lc = lines_of(slurp(kDir + "est_csv2.csv"));
  ASSERT_EQ(la.size(), lc.size());
  for (std::size_t i = 0; i < la.size(); ++i) {
    const auto fa = heliest::test::split_fields(la[i]), fc = heliest::test::split_fields(lc[i]);
    ASSERT_EQ(fa.size(), fc.size()) << "row " << i;
    EXPECT_EQ(fc[0], fa[0]) << "row " << i;  // the time, exactly
    for (std::size_t k = 1; k < fa.size(); ++k)  // degrees <-> radians: a few ulps of latitude
      ASSERT_TRUE(field_matches(fc[k], fa[k])) << "row " << i << " column " << k << ": " << fc[k] << " vs " << fa[k];
  }
}

// The same inputs as a sensor CSV version 2 stamped in Unix time (2024): imu rows with their dt_s
// (the intervals of the time tags), GPS in degrees. The estimate must be the same, row by row, at
// times shifted by exactly the epoch's offset: int64 microseconds lose nothing at 1.7e15 us.
TEST_F(HeliestRun, ASensorCsvVersion2InUnixTimeGivesTheSameEstimate) {
  const std::string v1 = kDir + "inputs_v1.csv", v2 = kDir + "inputs_v2.csv";
  ASSERT_EQ(run(kCan + " decode --log " + capture() + " --format sensor-csv --out " + v1).status, 0);
  const heliest::TimeUs offset = 1710773351206000 - 100000000;  // synth starts at 100 s
  {
    std::ifstream in(v1);
    std::ofstream out(v2);
    out << heliest::io::kSensorCsvV2Magic << "\n" << heliest::io::kSensorCsvV2Header << "\n";
    heliest::io::SensorCsvReader r(in);
    heliest::io::SensorRecord rec;
    heliest::TimeUs last_imu = -1;
    while (r.next(rec)) {
      if (std::holds_alternative<heliest::can::ImuIncrement>(rec.message)) {
        // The first: the 100 Hz period heliest-run assumes before it has an interval.
        rec.dt_s = last_imu < 0 ? 0.01 : heliest::seconds<double>(rec.time_us - last_imu);
        last_imu = rec.time_us;
      }
      rec.time_us += offset;
      ASSERT_TRUE(heliest::io::write_sensor_csv_v2_row(out, rec));
    }
    ASSERT_EQ(r.malformed_lines(), 0U);
  }
  const Result a = run(kRun + " --csv " + v1 + " --out " + kDir + "est_v1.csv");
  const Result b = run(kRun + " --csv " + v2 + " --out " + kDir + "est_v2.csv");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find("mode navigating"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("gps: ok; received 15, fused 15"), std::string::npos) << b.err;
  const auto ra = lines_of(slurp(kDir + "est_v1.csv")), rb = lines_of(slurp(kDir + "est_v2.csv"));
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_GT(ra.size(), 250U);
  EXPECT_EQ(ra[0], rb[0]);  // the header
  const auto micros = [](const std::string& field) {  // "S.UUUUUU" -> microseconds, in integers
    const auto dot = field.find('.');
    return std::stoll(field.substr(0, dot)) * 1000000 + std::stoll(field.substr(dot + 1));
  };
  for (std::size_t i = 1; i < ra.size(); ++i) {
    const auto fa = heliest::test::split_fields(ra[i]), fb = heliest::test::split_fields(rb[i]);
    ASSERT_EQ(fa.size(), fb.size()) << "row " << i;
    EXPECT_EQ(micros(fb[0]) - micros(fa[0]), offset) << "row " << i;
    for (std::size_t c = 1; c < fa.size(); ++c)
      ASSERT_TRUE(field_matches(fb[c], fa[c])) << "row " << i << " column " << c << ": " << fb[c] << " vs " << fa[c];
  }
}

// heliest-run applies the settings' magnetometer calibration: a hard iron equal to the (constant)
// reading leaves no field, so every magnetometer row is rejected; without the settings none is.
TEST_F(HeliestRun, TheSettingsMagnetometerCalibrationIsApplied) {
  const std::string csv = kDir + "mag.csv", cfg = kDir + "hard_iron.toml";
  {
    std::ofstream out(csv);
    out << "# heliest-sensor-csv 2\ntime_us,kind,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,"
           "mag_x_gauss,mag_y_gauss,mag_z_gauss\n";
    for (int k = 1; k <= 40; ++k) {
      out << k * 10000 << ",imu,0.01,0,0,0,0,0,-0.0980665,,,\n";
      if (k % 4 == 0) out << k * 10000 << ",magnetometer,,,,,,,,0.21,-0.02,0.43\n";
    }
  }
  { std::ofstream(cfg) << "[magnetometer]\nhard_iron = [0.21, -0.02, 0.43]\n"; }
  Result r = run(kRun + " --csv " + csv + " --out /dev/null");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("magnetometer 10, magnetometer below"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("below 0.001 gauss 0;"), std::string::npos) << r.err;
  r = run(kRun + " --csv " + csv + " --config " + cfg + " --out /dev/null");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("magnetometer 0, magnetometer below"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("below 0.001 gauss 10;"), std::string::npos) << r.err;
}

TEST_F(HeliestRun, TheEstimateFollowsTheSyntheticTruth) {
  // heliest-can synth: level and at rest at the first fix, turning at 0.1 rad/s from yaw 0 at
  // t = 100 s (compass and gyro agree), GPS noise 7 cm.
  const Result r = run(kRun + " --log " + capture() + " --out " + kDir + "est_truth.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto v = last_row(slurp(kDir + "est_truth.csv"));
  ASSERT_EQ(v.size(), 35U);  // time[s], then the estimate CSV schema's 34 columns
  const double t = v[0];
  EXPECT_NEAR(t, 102.99, 1e-9);
  EXPECT_NEAR(v[2], 0, 0.02);                 // roll
  EXPECT_NEAR(v[3], 0, 0.02);                 // pitch
  EXPECT_NEAR(v[4], 0.1 * (t - 100), 0.03);   // yaw
  for (int i = 5; i < 8; ++i) EXPECT_NEAR(v[i], 0, 0.5) << "position " << i;
  EXPECT_NE(r.err.find("mode navigating"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gps: ok; received 15, fused 15"), std::string::npos) << r.err;
}

TEST_F(HeliestRun, UnusableInputGetsAMessageAndExitStatusOne) {
  Result r = run(kRun + " --log /nonexistent/capture.log");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot open capture '/nonexistent/capture.log'"), std::string::npos) << r.err;

  const std::string bad_csv = kDir + "bad.csv";
  { std::ofstream(bad_csv) << "time,kind\n1,imu\n"; }
  r = run(kRun + " --csv " + bad_csv + " --out /dev/null");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("line 1: header lacks"), std::string::npos) << r.err;

  // A sensor CSV of a version this reader does not know; a version 2 file's bad row, by line and column.
  { std::ofstream(bad_csv) << "# heliest-sensor-csv 3\ntime_us,kind\n"; }
  r = run(kRun + " --csv " + bad_csv + " --out /dev/null");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("line 1: column 1: unsupported version line '# heliest-sensor-csv 3'"), std::string::npos) << r.err;
  { std::ofstream(bad_csv) << "# heliest-sensor-csv 2\ntime_us,kind,yaw_rad\n1000,compass,nan\n"; }
  r = run(kRun + " --csv " + bad_csv + " --out /dev/null");
  EXPECT_EQ(r.status, 1);  // no increments
  EXPECT_NE(r.err.find(":3: skipped: column 'yaw_rad': not a finite number: 'nan'"), std::string::npos) << r.err;

  const std::string no_imu = kDir + "noimu.log";
  { std::ofstream(no_imu) << "(1.000000) can0 123#00\ngarbage\n"; }
  r = run(kRun + " --log " + no_imu + " --out /dev/null");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no usable 3502 increments"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(":2: skipped:"), std::string::npos) << r.err;

  r = run(kRun + " --can heliestnone0 --out /dev/null");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.err.find("no SocketCAN") != std::string::npos ||
              r.err.find("no CAN interface named 'heliestnone0'") != std::string::npos) << r.err;
}

TEST_F(HeliestRun, UsageErrorsExitTwo) {
  EXPECT_EQ(run(kRun).status, 2);
  EXPECT_EQ(run(kRun + " --log a --csv b").status, 2);
  const Result r = run(kRun + " --log x --origin 91,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--origin wants LAT,LON,ALT"), std::string::npos) << r.err;
  EXPECT_EQ(run(kRun + " --log x --publish-rate fast").status, 2);
}

class Replay : public ::testing::TestWithParam<const char*> {};

TEST_P(Replay, TheCheckedInCaptureGivesTheReferenceOutput) {
  const std::string name = GetParam(), ref = std::string(HELIEST_REPLAY_DIR) + "/" + name;
  // As tools/update-replay runs it: in a scratch directory, the capture under its own name.
  const std::string dir = kDir + "replay_" + name;
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir + " && cp " + ref + ".log " + dir).c_str()), 0);
  const Result r = run("cd " + dir + " && " + kRun + " --log " + name +
                       ".log --out estimate.csv --publish-log 3501.log");
  ASSERT_EQ(r.status, 0) << r.err;

  // The summary: every count, exactly.
  const auto got_summary = lines_of(r.err), want_summary = lines_of(slurp(ref + ".summary.txt"));
  ASSERT_FALSE(want_summary.empty()) << "no reference: tools/update-replay";
  EXPECT_EQ(got_summary, want_summary);

  // The estimate CSV: the header and the number of rows exactly, the fields as field_matches.
  const auto got = lines_of(slurp(dir + "/estimate.csv")), want = lines_of(slurp(ref + ".estimate.csv"));
  ASSERT_EQ(got.size(), want.size());
  ASSERT_FALSE(want.empty());
  EXPECT_EQ(got[0], want[0]);
  int mismatches = 0;
  for (std::size_t i = 1; i < want.size() && mismatches < 10; ++i) {
    const auto g = heliest::test::split_fields(got[i]), w = heliest::test::split_fields(want[i]);
    ASSERT_EQ(g.size(), w.size()) << "row " << i;
    for (std::size_t k = 0; k < w.size(); ++k)
      if (!field_matches(g[k], w[k])) {
        ADD_FAILURE() << "row " << i << " column " << heliest::test::split_fields(want[0])[k] << ": " << g[k] << ", reference " << w[k];
        ++mismatches;
      }
  }

  // The 3501 frames: identifiers and times exactly (their values are the CSV's, checked above).
  auto heads = [](const std::vector<std::string>& v) {
    std::vector<std::string> h;
    for (const std::string& l : v) h.push_back(l.substr(0, l.find('#')));
    return h;
  };
  const auto got_pub = lines_of(slurp(dir + "/3501.log")), want_pub = lines_of(slurp(ref + ".3501.log"));
  EXPECT_EQ(heads(got_pub), heads(want_pub));
}

INSTANTIATE_TEST_SUITE_P(Captures, Replay, ::testing::Values("capture-100hz", "capture-200hz"));

// Independent of the reference: at 200 Hz the IMU interval comes from the stamps and the 3501 rate
// is the default 10 Hz on the estimate's time: 2 s of increments from t = 5 ms, so one frame in each
// 100 ms period, the first at the first step (5 ms), then at 0.1, 0.2, ... 2.0 s: 21 frames.
TEST(Replay, At200HzTheIntervalAndThe3501RateComeFromTheTimeStamps) {
  const std::string dir = kDir + "replay_rate";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const Result r = run(kRun + " --log " + HELIEST_REPLAY_DIR + "/capture-200hz.log --out " + dir +
                       "/estimate.csv --publish-log " + dir + "/3501.log");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("IMU interval from its time tags 5000 us"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mode navigating"), std::string::npos) << r.err;
  const auto rows = lines_of(slurp(dir + "/estimate.csv"));
  EXPECT_EQ(rows.size(), 1U + 400U);  // one row per increment
  const auto pub = lines_of(slurp(dir + "/3501.log"));
  ASSERT_EQ(pub.size(), 21U);
  for (std::size_t i = 0; i < pub.size(); ++i) {
    // "(SECONDS.USEC) can0 120##..." : the frame's estimate time, 100 ms apart.
    const double t = std::atof(pub[i].c_str() + 1);
    EXPECT_NEAR(t, i == 0 ? 0.005 : 0.1 * double(i), 1e-6) << pub[i];
  }
}

}  // namespace

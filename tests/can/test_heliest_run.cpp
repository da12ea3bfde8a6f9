// heliest-run end to end on files: a capture and its sensor CSV give byte-identical estimates, the
// estimate follows the synthetic truth, and unusable input gets a message and a non-zero exit.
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
}

TEST_F(HeliestRun, TheEstimateFollowsTheSyntheticTruth) {
  // heliest-can synth: level and at rest at the first fix, turning at 0.1 rad/s from yaw 0 at
  // t = 100 s (compass and gyro agree), GPS noise 7 cm.
  const Result r = run(kRun + " --log " + capture() + " --out " + kDir + "est_truth.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto v = last_row(slurp(kDir + "est_truth.csv"));
  ASSERT_EQ(v.size(), 34U);  // time[s], then the estimate CSV schema's 33 columns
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

}  // namespace

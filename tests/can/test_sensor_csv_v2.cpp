// The sensor CSV version 2: write-read round trips of every kind (Unix-epoch times included), the
// gps row's accuracy and velocity records, the version line, and every kind's errors reported with
// their line and column; the real logs' CSVs (tools/ulog-import's output) read without an error.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "can/sensor_csv.hpp"
#include "heliest/common/constants.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::io {
namespace {

struct Written {
  SensorRecord rec;
  bool has_acc = false, has_vel = false;
  can::GpsAccuracy acc;
  can::GpsVelocity vel;
};

// Every kind, times increasing from a Unix-epoch start (2024, beyond a DF@20 tag's 2^20 s).
std::vector<Written> random_records(int n) {
  heliest_support::Rng rng(12);
  const auto u = [&](double a) { return rng.uniform(-a, a); };
  std::vector<Written> out;
  TimeUs t = 1710773351206000;
  for (int i = 0; i < n; ++i) {
    t += 1 + static_cast<TimeUs>(rng() % 5000);
    Written w;
    w.rec.time_us = t;
    switch (i % 7) {
      case 0: { can::ImuIncrement m; for (auto& v : m.delta_theta) v = u(0.01); for (auto& v : m.delta_velocity) v = u(0.5);
                w.rec.dt_s = rng.uniform(0.001, 0.02); w.rec.message = m; break; }
      case 1: { can::ImuRate m; for (auto& v : m.rate) v = u(35); for (auto& v : m.specific_force) v = u(150);
                w.rec.message = m; break; }
      case 2: { can::AccelerometerVector m; for (auto& v : m.specific_force) v = u(150); w.rec.message = m; break; }
      case 3: { can::MagnetometerVector m; for (auto& v : m.field) v = u(0.6); w.rec.message = m; break; }
      case 4: { can::CompassYaw m; m.yaw = u(3); w.rec.message = m; break; }
      case 5: { can::Inclinometers m; m.roll = u(3); m.pitch = u(1.5); w.rec.message = m; break; }
      case 6: {
        can::GpsFix m;
        m.latitude = u(pi / 2);
        m.longitude = u(pi);
        m.altitude = u(1000);
        m.quality = static_cast<std::uint16_t>(rng() % 6);
        m.satellites = static_cast<std::uint16_t>(rng() % 20);
        w.rec.message = m;
        // Every combination: accuracy (one or both), velocity, neither.
        const int c = static_cast<int>(rng() % 4);
        w.has_acc = c & 1;
        w.has_vel = c & 2;
        w.acc.horizontal = rng.uniform(0.1, 5);
        w.acc.vertical = (rng() % 3) ? rng.uniform(0.1, 8) : 0;  // 0: not reported
        w.vel.velocity_north = u(20);
        w.vel.velocity_east = u(20);
        w.vel.velocity_down = u(5);
        w.vel.accuracy = rng.uniform(0.05, 1);
        break;
      }
    }
    out.push_back(w);
  }
  return out;
}

void expect_same(const double* a, const double* b, int n) {
  for (int i = 0; i < n; ++i) EXPECT_EQ(a[i], b[i]) << i;
}

TEST(SensorCsvV2, EveryKindRoundTrips) {
  const auto recs = random_records(700);
  std::stringstream io;
  io << kSensorCsvV2Magic << "\n# written by the test\n" << kSensorCsvV2Header << "\n";
  for (const auto& w : recs)
    ASSERT_TRUE(write_sensor_csv_v2_row(io, w.rec, w.has_acc ? &w.acc : nullptr, w.has_vel ? &w.vel : nullptr));
  SensorCsvReader reader(io);
  SensorRecord got;
  std::size_t k = 0;
  int accs = 0, vels = 0;
  while (reader.next(got)) {
    ASSERT_LT(k, recs.size());
    const Written& w = recs[k];
    EXPECT_EQ(got.time_us, w.rec.time_us);  // int64 microseconds, exact in any epoch
    // The message's own tag: the time modulo 2^20 s (the Unix time does not fit DF@20).
    std::visit([&](const auto& g) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(g)>, std::monostate>) {
        EXPECT_EQ(g.time_tag.to_us(), w.rec.time_us % ((TimeUs{1} << 20) * us_per_second));
      }
    }, got.message);
    if (const auto* a = std::get_if<can::GpsAccuracy>(&got.message)) {
      ASSERT_TRUE(w.has_acc);
      EXPECT_EQ(a->horizontal, w.acc.horizontal);
      EXPECT_EQ(a->vertical, w.acc.vertical);  // an empty cell reads back as 0, not reported
      ++accs;
      continue;
    }
    if (const auto* v = std::get_if<can::GpsVelocity>(&got.message)) {
      ASSERT_TRUE(w.has_vel);
      EXPECT_EQ(v->velocity_north, w.vel.velocity_north);
      EXPECT_EQ(v->velocity_east, w.vel.velocity_east);
      EXPECT_EQ(v->velocity_down, w.vel.velocity_down);
      EXPECT_EQ(v->accuracy, w.vel.accuracy);
      ++vels;
      continue;
    }
    ASSERT_EQ(got.message.index(), w.rec.message.index()) << "record " << k;
    ++k;
    std::visit([&](const auto& g) {
      using M = std::decay_t<decltype(g)>;
      if constexpr (std::is_same_v<M, can::ImuIncrement>) {
        const auto& x = std::get<M>(w.rec.message);
        EXPECT_EQ(got.dt_s, w.rec.dt_s);
        expect_same(g.delta_theta, x.delta_theta, 3);
        expect_same(g.delta_velocity, x.delta_velocity, 3);
      } else if constexpr (std::is_same_v<M, can::ImuRate>) {
        const auto& x = std::get<M>(w.rec.message);
        EXPECT_EQ(got.dt_s, 0.0);  // rates: the interval comes from the stamps
        expect_same(g.rate, x.rate, 3);
        expect_same(g.specific_force, x.specific_force, 3);
      } else if constexpr (std::is_same_v<M, can::AccelerometerVector>) {
        expect_same(g.specific_force, std::get<M>(w.rec.message).specific_force, 3);
      } else if constexpr (std::is_same_v<M, can::MagnetometerVector>) {
        expect_same(g.field, std::get<M>(w.rec.message).field, 3);
      } else if constexpr (std::is_same_v<M, can::CompassYaw>) {
        EXPECT_EQ(g.yaw, std::get<M>(w.rec.message).yaw);
      } else if constexpr (std::is_same_v<M, can::Inclinometers>) {
        EXPECT_EQ(g.roll, std::get<M>(w.rec.message).roll);
        EXPECT_EQ(g.pitch, std::get<M>(w.rec.message).pitch);
      } else if constexpr (std::is_same_v<M, can::GpsFix>) {
        const auto& x = std::get<M>(w.rec.message);
        // Radians -> degrees (%.17g, exact) -> radians: two roundings of a product, a few ulps.
        EXPECT_NEAR(g.latitude, x.latitude, 4e-16 * pi);
        EXPECT_NEAR(g.longitude, x.longitude, 4e-16 * pi);
        EXPECT_EQ(g.altitude, x.altitude);
        EXPECT_EQ(g.quality, x.quality);
        EXPECT_EQ(g.satellites, x.satellites);
      }
    }, got.message);
  }
  EXPECT_EQ(k, recs.size());
  EXPECT_EQ(reader.malformed_lines(), 0U);
  EXPECT_EQ(reader.version(), 2);
  EXPECT_GT(accs, 20);
  EXPECT_GT(vels, 20);
}

TEST(SensorCsvV2, GpsAccuracyAndVelocityComeBeforeTheirFixWithItsTime) {
  std::istringstream in(std::string(kSensorCsvV2Magic) + "\n# origin 47.5 8.25 480.5\n" +
                        "time_us,kind,lat_deg,lon_deg,alt_m,h_acc_m,v_acc_m,vn_mps,ve_mps,vd_mps,vel_acc_mps,"
                        "fix_quality,satellites\n"
                        "5000000,gps,47.5,8.25,481,2.5,,1,-2,0.5,0.25,1,9\n");
  SensorCsvReader r(in);
  SensorRecord a, v, f;
  ASSERT_TRUE(r.next(a));
  ASSERT_TRUE(r.next(v));
  ASSERT_TRUE(r.next(f));
  SensorRecord none;
  EXPECT_FALSE(r.next(none));
  ASSERT_TRUE(r.origin_deg());
  EXPECT_EQ((*r.origin_deg())[0], 47.5);
  EXPECT_EQ((*r.origin_deg())[1], 8.25);
  EXPECT_EQ((*r.origin_deg())[2], 480.5);
  EXPECT_EQ(std::get<can::GpsAccuracy>(a.message).horizontal, 2.5);
  EXPECT_EQ(std::get<can::GpsAccuracy>(a.message).vertical, 0.0);  // empty: not reported
  EXPECT_EQ(std::get<can::GpsVelocity>(v.message).velocity_east, -2.0);
  EXPECT_EQ(std::get<can::GpsVelocity>(v.message).accuracy, 0.25);
  const auto& fix = std::get<can::GpsFix>(f.message);
  EXPECT_EQ(fix.latitude, 47.5 * pi / 180);
  EXPECT_EQ(fix.satellites, 9);
  for (const SensorRecord* x : {&a, &v, &f}) {
    EXPECT_EQ(x->time_us, 5000000);
    EXPECT_EQ(x->line, 4U);
  }
  EXPECT_EQ(r.rows(), 1U);
}

// A version 1 file reads as it always did: the same messages, time tags in seconds.
TEST(SensorCsvV2, VersionOneFilesStillRead) {
  std::istringstream in(std::string("# a version 1 file\n") + kSensorCsvHeader + "\n" +
                        "100.25,compass,,,,,,,0.5,,,,,,,\n"
                        "100.5,imu,0.001,0.002,0.003,0.1,0.2,0.3,,,,,,,,\n");
  SensorCsvReader r(in);
  SensorRecord a, b;
  ASSERT_TRUE(r.next(a));
  ASSERT_TRUE(r.next(b));
  EXPECT_EQ(r.version(), 1);
  EXPECT_EQ(a.time_us, 100250000);
  EXPECT_EQ(std::get<can::CompassYaw>(a.message).time_tag.seconds(), 100.25);
  EXPECT_EQ(b.dt_s, 0.0);  // version 1: the interval from the time tags
  EXPECT_EQ(std::get<can::ImuIncrement>(b.message).delta_velocity[2], 0.3);
}

TEST(SensorCsvV2, WrongVersionsAndHeadersAreRefusedWithTheReason) {
  const auto refuse = [](const std::string& text, const char* want) {
    std::istringstream in(text);
    SensorCsvReader r(in);
    SensorRecord s;
    EXPECT_FALSE(r.next(s)) << text;
    EXPECT_FALSE(r.header_ok());
    ASSERT_FALSE(r.errors().empty()) << text;
    EXPECT_NE(r.errors()[0].message.find(want), std::string::npos) << r.errors()[0].message;
  };
  refuse("# heliest-sensor-csv 3\ntime_us,kind\n", "unsupported version line '# heliest-sensor-csv 3'");
  refuse("# heliest-sensor-csv 2.0\ntime_us,kind\n", "unsupported version");
  refuse("time_us,kind,yaw_rad\n1,compass,0.1\n", "does not start with the version line");
  refuse(std::string(kSensorCsvV2Magic) + "\ntime_us,kind,yaw_deg\n", "column 3: unknown column 'yaw_deg'");
  refuse(std::string(kSensorCsvV2Magic) + "\ntime_us,yaw_rad\n", "lacks the column kind");
  refuse(std::string(kSensorCsvV2Magic) + "\ntime_us,kind,yaw_rad,yaw_rad\n", "named twice");
}

// Each kind's errors: the line, the column and what is wrong; the row is skipped and counted.
TEST(SensorCsvV2, BadRowsAreReportedWithTheirLineAndColumnAndSkipped) {
  std::string text = std::string(kSensorCsvV2Magic) + "\n" + kSensorCsvV2Header + "\n";
  // One row per case; columns in kSensorCsvV2Header's order (32 cells).
  using Cells = std::vector<std::pair<int, std::string>>;
  const auto row = [](const std::string& t, const std::string& kind, const Cells& cells) {
    std::vector<std::string> c(32);
    c[0] = t;
    c[1] = kind;
    for (const auto& [i, v] : cells) c[static_cast<std::size_t>(i)] = v;
    std::string s;
    for (std::size_t i = 0; i < c.size(); ++i) s += (i ? "," : "") + c[i];
    return s + "\n";
  };
  // Column indices: 2 dt_s, 3-5 dtheta, 6-8 dv, 9-11 gyro, 12-14 accel, 15-17 mag, 18 lat, 19 lon,
  // 20 alt, 21 h_acc, 22 v_acc, 23-25 vn ve vd, 26 vel_acc, 27 fix_quality, 28 satellites, 29 yaw,
  // 30 roll, 31 pitch.
  const auto imu = [](const char* dt) {
    return Cells{{2, dt}, {3, "0"}, {4, "0"}, {5, "0"}, {6, "0"}, {7, "0"}, {8, "0"}};
  };
  const std::pair<std::string, const char*> cases[] = {
      {row("1000", "imu", imu("0.004")), nullptr},                                  // 3 ok
      {row("2000", "imu", imu("")), "column 'dt_s': empty"},                        // 4
      {row("3000", "imu", imu("0")), "column 'dt_s': must be > 0"},                 // 5
      {row("4000", "imu", imu("nan")), "column 'dt_s': not a finite number: 'nan'"},  // 6
      {row("1000", "imu", imu("0.004")), "column 'time_us': 1000 repeats the previous imu row's 1000"},  // 7
      {row("500", "imu", imu("0.004")), "column 'time_us': 500 is before"},         // 8
      {row("1.5e6", "compass", {{29, "0.1"}}), "column 'time_us': not a whole number of microseconds: '1.5e6'"},
      {row("1000", "imu_rate", {{9, "1"}, {10, "2"}, {11, "inf"}, {12, "0"}, {13, "0"}, {14, "-9.8"}}),
       "column 'gyro_z_radps': not a finite number: 'inf'"},                         // 10
      {row("1000", "accelerometer", {{12, "0"}, {13, "0"}}), "column 'accel_z_mps2': empty"},  // 11
      {row("1000", "magnetometer", {{15, "0.2"}, {16, "0"}, {17, "0.4"}, {29, "1"}}),
       "column 'yaw_rad': not used by a magnetometer row"},                          // 12
      {row("1000", "gps", {{18, "91"}, {19, "8"}, {20, "400"}, {27, "1"}}), "column 'lat_deg': beyond +-90"},  // 13
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {21, "0"}, {27, "1"}}),
       "column 'h_acc_m': must be > 0, got 0"},                                      // 14
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {22, "-1"}, {27, "1"}}),
       "column 'v_acc_m': must be > 0, got -1"},                                     // 15
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {21, "nan"}, {27, "1"}}),
       "column 'h_acc_m': not a finite number: 'nan'"},                              // 16
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {23, "1"}, {24, "1"}, {25, "0"}, {27, "1"}}),
       "column 'vel_acc_mps': empty, but the row gives a velocity"},                 // 17
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {23, "1"}, {24, "1"}, {25, "0"}, {26, "0"}, {27, "1"}}),
       "column 'vel_acc_mps': must be > 0"},                                         // 18
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {27, "1.5"}}), "column 'fix_quality': must be a whole number"},
      {row("1000", "gps", {{18, "47"}, {19, "8"}, {20, "400"}, {27, "1"}}), nullptr},  // 20 ok
      {row("1000", "compass", {}), "column 'yaw_rad': empty"},                      // 21
      {row("1000", "inclinometers", {{30, "0.1"}, {31, "x"}}), "column 'pitch_rad': not a finite number: 'x'"},
      {row("1000", "sonar", {}), "column 'kind': unknown kind 'sonar'"},             // 23
      {"1000,compass,0.1\n", "3 fields, the header has 32"},                         // 24
  };
  for (const auto& c : cases) text += c.first;
  std::istringstream in(text);
  SensorCsvReader r(in);
  SensorRecord s;
  int ok = 0;
  while (r.next(s)) ++ok;
  EXPECT_EQ(ok, 2);
  std::size_t e = 0, line = 3;
  for (const auto& c : cases) {
    if (c.second) {
      ASSERT_LT(e, r.errors().size());
      EXPECT_EQ(r.errors()[e].line, line) << c.second;
      EXPECT_NE(r.errors()[e].message.find(c.second), std::string::npos) << "line " << line << ": " << r.errors()[e].message;
      ++e;
    }
    ++line;
  }
  EXPECT_EQ(r.malformed_lines(), e);
  EXPECT_EQ(r.errors().size(), e);
}

TEST(SensorCsvV2, TheWriterRefusesWhatTheReaderWouldRefuse) {
  std::ostringstream out;
  SensorRecord r;
  r.message = can::ImuIncrement{};  // dt_s 0
  EXPECT_FALSE(write_sensor_csv_v2_row(out, r));
  r.dt_s = 0.01;
  std::get<can::ImuIncrement>(r.message).delta_theta[0] = NAN;
  EXPECT_FALSE(write_sensor_csv_v2_row(out, r));
  r.message = can::GpsAccuracy{};
  EXPECT_FALSE(write_sensor_csv_v2_row(out, r));  // goes into its fix's row
  r.message = can::GpsFix{};
  can::GpsVelocity v;  // accuracy 0
  EXPECT_FALSE(write_sensor_csv_v2_row(out, r, nullptr, &v));
  can::GpsAccuracy a;
  a.horizontal = -1;
  EXPECT_FALSE(write_sensor_csv_v2_row(out, r, &a));
  r.message = can::NavSolution{};
  EXPECT_FALSE(write_sensor_csv_v2_row(out, r));
  EXPECT_TRUE(out.str().empty());
}

// The importer's output of the real logs reads without a malformed row. The CSVs are made by the
// ctest fixture (tests/can/CMakeLists.txt) in HELIEST_REALDATA_CSV_DIR; absent: skipped.
TEST(SensorCsvV2, TheRealLogsImportedCsvsReadWithoutErrors) {
  const char* dir = std::getenv("HELIEST_REALDATA_CSV_DIR");
  if (!dir || !*dir) GTEST_SKIP() << "HELIEST_REALDATA_CSV_DIR not set (no real logs or no importer Python)";
  int files = 0;
  for (const char* stem : {"sample", "sample_log_small", "sample_logging_tagged_and_default_params",
                           "sample_px4_events", "motor_failure", "battery_brownout"}) {
    const std::string path = std::string(dir) + "/" + stem + ".csv";
    std::ifstream f(path);
    if (!f) continue;
    ++files;
    SensorCsvReader r(f);
    SensorRecord s;
    std::uint64_t imu = 0, gps = 0, mag = 0;
    while (r.next(s)) {
      imu += std::holds_alternative<can::ImuIncrement>(s.message) || std::holds_alternative<can::ImuRate>(s.message);
      gps += std::holds_alternative<can::GpsFix>(s.message);
      mag += std::holds_alternative<can::MagnetometerVector>(s.message);
    }
    EXPECT_TRUE(r.header_ok()) << path;
    EXPECT_EQ(r.version(), 2) << path;
    EXPECT_EQ(r.malformed_lines(), 0U) << path << ": " << (r.errors().empty() ? "" : r.errors()[0].message);
    EXPECT_GT(imu, 100U) << path;
    EXPECT_GT(mag, 0U) << path;
    RecordProperty(stem, std::to_string(imu) + " imu, " + std::to_string(mag) + " mag, " + std::to_string(gps) + " gps");
  }
  if (files == 0) GTEST_SKIP() << "no imported CSV in " << dir;
}

}  // namespace
}  // namespace heliest::io

// The input sources heliest-run reads: a capture and a sensor CSV of the same messages give the
// same samples; foreign, corrupt, out-of-order and malformed input is counted by reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "can/capture.hpp"
#include "can/message_source.hpp"
#include "can/sensor_csv.hpp"

namespace heliest::io {
namespace {

std::string temp_path(const char* name) {
  return ::testing::TempDir() + "heliest_" + name;
}

can::ImuIncrement imu(double t, double dth) {
  can::ImuIncrement m;
  m.time_tag.raw = can::TimeTag::from_seconds(t).raw;
  m.delta_theta[0] = dth;
  return m;
}

TEST(MessageSource, CaptureCountsEveryKindOfBadInput) {
  const std::string path = temp_path("mixed.log");
  {
    std::ofstream out(path);
    CaptureWriter cap(out, "can0");
    cap.add(0.00, imu(10.00, 0.001));
    cap.add(0.01, imu(10.01, 0.002));
    cap.add(0.02, imu(10.01, 0.003));  // repeated tag
    cap.add(0.03, imu(10.00, 0.004));  // backwards
    cap.add(0.04, imu(10.05, 0.005));  // gap: 3 increments lost
    can::Frame bad;
    can::encode(imu(10.06, 0.006), bad);
    bad.data[20] ^= 1;  // data checksum
    CandumpWriter w(out);
    w.write(1700000000LL * 1000000000 + 50000000, "can0", bad);
    can::Frame foreign;
    foreign.id = 0x7E0;
    foreign.len = 2;
    w.write(1700000000LL * 1000000000 + 60000000, "can0", foreign);
    out << "not a candump line\n";
    out << "(1700000000.065000) can0 20000040#0000000000000000\n";  // bus-off, as candump -e logs it
    cap.add(0.07, imu(10.06, 0.007));
  }
  std::string why;
  auto src = open_capture(path, &why);
  ASSERT_TRUE(src) << why;
  Sample s;
  std::vector<double> dth;
  while (src->next(s) == SourceStatus::kSample) dth.push_back(std::get<can::ImuIncrement>(s.message).delta_theta[0]);
  ASSERT_EQ(dth.size(), 4U);
  EXPECT_NEAR(dth[3], 0.007, 1e-9);
  const SourceStats& st = src->stats();
  EXPECT_EQ(st.frames_read, 9U);
  EXPECT_EQ(st.error_frames.frames, 1U);
  EXPECT_EQ(st.error_frames.of(ErrorClass::kBusOff), 1U);
  EXPECT_EQ(st.foreign_frames, 1U);
  EXPECT_EQ(st.decode.decoded(), 6U);
  EXPECT_EQ(st.decode[can::DecodeError::kBadDataChecksum], 1U);
  EXPECT_EQ(st.time.repeated, 1U);
  EXPECT_EQ(st.time.backwards, 1U);
  EXPECT_EQ(st.time.gaps, 1U);
  EXPECT_EQ(st.time.missing_increments, 3U);
  EXPECT_EQ(st.malformed_lines, 1U);
  ASSERT_EQ(st.line_errors.size(), 1U);
  EXPECT_EQ(st.line_errors[0].line, 8U);

  std::ostringstream summary;
  print_summary(summary, "in", st);
  EXPECT_NE(summary.str().find("frames read 9 (1 not heliest's, skipped), error frames 1 bus-off 1, decoded 6, "
                               "rejected 1, bad_data_checksum 1"),
            std::string::npos) << summary.str();
  EXPECT_NE(summary.str().find("gaps 1 (samples dropped 3)"), std::string::npos) << summary.str();
  EXPECT_NE(summary.str().find("in:8: skipped:"), std::string::npos) << summary.str();
  std::remove(path.c_str());
}

TEST(MessageSource, CaptureAndItsSensorCsvGiveTheSameSamples) {
  const std::string log = temp_path("same.log"), csv = temp_path("same.csv");
  {
    std::ofstream out(log);
    CaptureWriter cap(out, "can0");
    for (int k = 0; k < 300; ++k) {
      const double t = 0.01 * k;
      cap.add(t, imu(200 + t, 1e-4 * k));
      if (k % 10 == 0) {
        can::CompassYaw y;
        y.time_tag.raw = can::TimeTag::from_seconds(200 + t).raw;
        y.yaw = 0.01 * k;
        cap.add(t, y);
        can::SystemStatus st;  // not a sensor: absent from the CSV
        st.time_tag = y.time_tag;
        cap.add(t, st);
      }
    }
  }
  std::string why;
  auto from_log = open_capture(log, &why);
  ASSERT_TRUE(from_log) << why;
  {
    std::ofstream out(csv);
    out << kSensorCsvHeader << "\n";
    Sample s;
    while (from_log->next(s) == SourceStatus::kSample) write_sensor_csv_row(out, s.message);
  }
  auto a = open_capture(log, &why);
  auto b = open_sensor_csv(csv, &why);
  ASSERT_TRUE(a && b) << why;
  Sample sa, sb;
  int n = 0;
  for (;;) {
    SourceStatus ra = a->next(sa);
    while (ra == SourceStatus::kSample && std::holds_alternative<can::SystemStatus>(sa.message)) ra = a->next(sa);
    const SourceStatus rb = b->next(sb);
    ASSERT_EQ(ra, rb);
    if (ra != SourceStatus::kSample) break;
    ASSERT_EQ(sa.message.index(), sb.message.index());
    EXPECT_EQ(sa.time_us, sb.time_us);
    if (auto* m = std::get_if<can::ImuIncrement>(&sa.message))
      EXPECT_EQ(m->delta_theta[0], std::get<can::ImuIncrement>(sb.message).delta_theta[0]);
    else
      EXPECT_EQ(std::get<can::CompassYaw>(sa.message).yaw, std::get<can::CompassYaw>(sb.message).yaw);
    ++n;
  }
  EXPECT_EQ(n, 330);
  EXPECT_EQ(b->stats().frames_read, 330U);
  std::remove(log.c_str());
  std::remove(csv.c_str());
}

TEST(MessageSource, UnusableInputsSayWhy) {
  std::string why;
  EXPECT_FALSE(open_capture("/nonexistent/heliest.log", &why));
  EXPECT_NE(why.find("cannot open capture '/nonexistent/heliest.log'"), std::string::npos) << why;
  EXPECT_FALSE(open_sensor_csv("/nonexistent/x.csv", &why));
  EXPECT_NE(why.find("cannot open sensor CSV"), std::string::npos) << why;
  EXPECT_FALSE(open_interface("heliestnone0", 100, &why));
  EXPECT_FALSE(why.empty());

  const std::string csv = temp_path("badheader.csv");
  { std::ofstream(csv) << "time,kind\n1,imu\n"; }
  auto src = open_sensor_csv(csv, &why);
  ASSERT_TRUE(src);
  Sample s;
  EXPECT_EQ(src->next(s), SourceStatus::kFailed);
  EXPECT_NE(src->error().find("line 1: header lacks"), std::string::npos) << src->error();
  std::remove(csv.c_str());
}

}  // namespace
}  // namespace heliest::io

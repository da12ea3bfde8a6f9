// candump log reader and writer: line syntax as can-utils writes it (classic, FD, extended, remote,
// error frames, 6 or 9 fractional digits), malformed lines reported by line number and skipped, and
// exact write-read round trips of random frames.
#include <gtest/gtest.h>

#include <sstream>

#include "can/candump_log.hpp"
#include "can/capture.hpp"
#include "heliest/can/codec.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::io {
namespace {

LogRecord parse_ok(const std::string& line) {
  LogRecord r;
  std::string why;
  EXPECT_EQ(parse_candump_line(line, r, &why), LineKind::kRecord) << line << ": " << why;
  return r;
}

TEST(CandumpLog, ParsesTheReferenceExamples) {
  // The two line shapes given in the SocketCAN reference note.
  LogRecord r = parse_ok("(1436509052.249713) vcan0 123#DEADBEEF");
  EXPECT_EQ(r.seconds, 1436509052);
  EXPECT_EQ(r.nanoseconds, 249713000U);
  EXPECT_EQ(r.interface, "vcan0");
  EXPECT_EQ(r.frame.id, 0x123U);
  EXPECT_FALSE(r.frame.fd);
  ASSERT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.frame.data[0], 0xDE);
  EXPECT_EQ(r.frame.data[3], 0xEF);

  r = parse_ok("(1436509052.249713) vcan0 123##1DEADBEEF");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.fd_flags, can::kFdBrs);
  EXPECT_EQ(r.frame.len, 4);
  // candump on Linux 6.x adds the FDF bit (0x4) to every FD frame: the same frame.
  r = parse_ok("(1436509052.249713) vcan0 123##5DEADBEEF");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.fd_flags, can::kFdBrs);
  r = parse_ok("(1436509052.249713) vcan0 123##4DEADBEEF");
  EXPECT_EQ(r.frame.fd_flags, 0);
}

TEST(CandumpLog, ParsesNineDigitsExtendedRemoteErrorAndSeparators) {
  LogRecord r = parse_ok("(0000000001.000000001) can1 1ABCDEF0#0102");
  EXPECT_EQ(r.seconds, 1);
  EXPECT_EQ(r.nanoseconds, 1U);
  EXPECT_EQ(r.frame.id, 0x1ABCDEF0U | can::kEffFlag);
  r = parse_ok("(5.000000) can0 7FF#R");
  EXPECT_EQ(r.frame.id, 0x7FFU | can::kRtrFlag);
  EXPECT_EQ(r.frame.len, 0);
  r = parse_ok("(5.000000) can0 7FF#R3");
  EXPECT_EQ(r.frame.len, 3);
  r = parse_ok("(5.000000) can0 20000040#0000000000000000");  // bus-off error frame
  EXPECT_EQ(r.frame.id, can::kErrFlag | 0x40U);
  r = parse_ok("(5.000000) can0 123#DE.AD.BE.EF");
  EXPECT_EQ(r.frame.len, 4);
  r = parse_ok("(5.000000) can0 123#1122334455667788_C");
  EXPECT_EQ(r.frame.len, 8);
  r = parse_ok("  (5.000000)\tcan0   123#01   R");  // spacing, and a trailing direction field
  EXPECT_EQ(r.frame.len, 1);
  r = parse_ok("(5.000000) can0 123##0");  // FD frame without data
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.len, 0);
}

TEST(CandumpLog, MalformedLinesSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"(1.123) can0 123#00", "6 or 9 fractional digits"},
      {"1.123456 can0 123#00", "(SECONDS.FRACTION)"},
      {"(1.12345a) can0 123#00", "fraction"},
      {"(1.123456) can0", "three fields"},
      {"(1.123456) can0 1234#00", "3 (standard) or 8 (extended)"},
      {"(1.123456) can0 800#00", "above 0x7FF"},
      {"(1.123456) can0 66931085##F0011", "bits above 0x3FFFFFFF"},  // found by fuzzing
      {"(1.123456) can0 123#0", "odd number"},
      {"(1.123456) can0 123#GG", "not hex"},
      {"(1.123456) can0 123#112233445566778899", "more than 8"},
      {"(1.123456) can0 123##", "flags digit"},
      {"(1.123456) can0 123##1112233445566778899", "valid FD length"},
      {"(1.123456) can0 123###1", "CAN XL"},
      {"(1.123456) can0 123 junk", "no '#'"},
      {"(1.123456) can0 123#00 extra", "unexpected text"},
      {"(1.123456) averyveryverylongname0 123#00", "longer than 15"},
  };
  for (const auto& [line, expect] : cases) {
    LogRecord r;
    std::string why;
    EXPECT_EQ(parse_candump_line(line, r, &why), LineKind::kMalformed) << line;
    EXPECT_NE(why.find(expect), std::string::npos) << line << " -> " << why;
  }
}

TEST(CandumpLog, ReaderSkipsBlankAndMalformedLinesAndReportsTheirNumbers) {
  std::istringstream in(
      "(1.000000) vcan0 100#01\n"
      "\n"
      "   \n"
      "(2.000000) vcan0 zzz#01\n"
      "(3.000000) vcan0 101##0\n"
      "garbage\n"
      "(4.000000000) vcan0 102#0203\r\n"
      "(5.000000) vcan0 103#04");  // no final newline
  CandumpReader reader(in);
  LogRecord r;
  std::vector<std::uint32_t> ids;
  while (reader.next(r)) ids.push_back(r.frame.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x100, 0x101, 0x102, 0x103}));
  EXPECT_EQ(reader.lines(), 8U);
  EXPECT_EQ(reader.records(), 4U);
  EXPECT_EQ(reader.blank_lines(), 2U);
  EXPECT_EQ(reader.malformed_lines(), 2U);
  ASSERT_EQ(reader.errors().size(), 2U);
  EXPECT_EQ(reader.errors()[0].line, 4U);
  EXPECT_EQ(reader.errors()[1].line, 6U);
}

TEST(CandumpLog, ReaderKeepsOnlyTheFirstMessagesButCountsEveryMalformedLine) {
  std::string text;
  for (int i = 0; i < 500; ++i) text += "bad line\n(1.000000) vcan0 100#00\n";
  std::istringstream in(text);
  CandumpReader reader(in, 10);
  LogRecord r;
  int n = 0;
  while (reader.next(r)) ++n;
  EXPECT_EQ(n, 500);
  EXPECT_EQ(reader.malformed_lines(), 500U);
  EXPECT_EQ(reader.errors().size(), 10U);
  EXPECT_EQ(reader.errors()[9].line, 19U);
}

TEST(CandumpLog, WriterMatchesCandumpsLineFormat) {
  LogRecord r;
  r.seconds = 1436509052;
  r.nanoseconds = 249713000;
  r.interface = "vcan0";
  r.frame.id = 0x123;
  r.frame.len = 4;
  const std::uint8_t d[] = {0xDE, 0xAD, 0xBE, 0xEF};
  std::copy(d, d + 4, r.frame.data);
  EXPECT_EQ(format_candump_line(r), "(1436509052.249713) vcan0 123#DEADBEEF");
  EXPECT_EQ(format_candump_line(r, 9), "(1436509052.249713000) vcan0 123#DEADBEEF");
  r.frame.fd = true;
  r.frame.fd_flags = can::kFdBrs;
  EXPECT_EQ(format_candump_line(r), "(1436509052.249713) vcan0 123##1DEADBEEF");
  r.frame.fd = false;
  r.frame.id = 0x1ABCDEF0 | can::kEffFlag;
  r.seconds = 0;
  r.nanoseconds = 5000;
  EXPECT_EQ(format_candump_line(r), "(0.000005) vcan0 1ABCDEF0#DEADBEEF");
  r.frame.id = 0x7FF | can::kRtrFlag;
  r.frame.len = 2;
  EXPECT_EQ(format_candump_line(r), "(0.000005) vcan0 7FF#R2");
  r.frame.id = can::kErrFlag | 0x4;
  r.frame.len = 0;
  EXPECT_EQ(format_candump_line(r), "(0.000005) vcan0 20000004#");
}

TEST(CandumpLog, RandomFramesRoundTripThroughWriterAndReader) {
  heliest_support::Rng rng(42);
  const int fd_lens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  std::vector<LogRecord> written;
  std::ostringstream out;
  CandumpWriter w(out, 9);
  for (int i = 0; i < 5000; ++i) {
    LogRecord r;
    r.seconds = static_cast<std::int64_t>(rng() % 4000000000ULL);
    r.nanoseconds = static_cast<std::uint32_t>(rng() % 1000000000ULL);
    r.interface = (i % 2) ? "vcan0" : "can1";
    can::Frame& f = r.frame;
    f.fd = rng() & 1;
    const bool ext = rng() & 1;
    f.id = ext ? (static_cast<std::uint32_t>(rng()) & can::kEffMask) | can::kEffFlag
               : static_cast<std::uint32_t>(rng()) & can::kSffMask;
    f.len = static_cast<std::uint8_t>(f.fd ? fd_lens[rng() % 16] : rng() % 9);
    f.fd_flags = f.fd ? static_cast<std::uint8_t>(rng() % 4) : 0;
    for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    w.write(r);
    written.push_back(r);
  }
  std::istringstream in(out.str());
  CandumpReader reader(in);
  LogRecord r;
  std::size_t k = 0;
  while (reader.next(r)) {
    ASSERT_LT(k, written.size());
    const LogRecord& e = written[k++];
    ASSERT_EQ(r.seconds, e.seconds);
    ASSERT_EQ(r.nanoseconds, e.nanoseconds);
    ASSERT_EQ(r.interface, e.interface);
    ASSERT_EQ(r.frame.id, e.frame.id);
    ASSERT_EQ(r.frame.fd, e.frame.fd);
    ASSERT_EQ(r.frame.fd_flags, e.frame.fd_flags);
    ASSERT_EQ(r.frame.len, e.frame.len);
    ASSERT_TRUE(std::equal(r.frame.data, r.frame.data + r.frame.len, e.frame.data));
  }
  EXPECT_EQ(k, written.size());
  EXPECT_EQ(reader.malformed_lines(), 0U);
}

TEST(CandumpLog, SixDigitWriterTruncatesToMicroseconds) {
  LogRecord r;
  r.seconds = 10;
  r.nanoseconds = 123456789;
  r.interface = "vcan0";
  r.frame.id = 0x100;
  const LogRecord back = parse_ok(format_candump_line(r, 6));
  EXPECT_EQ(back.nanoseconds, 123456000U);
}

TEST(CandumpLog, EncodedMessagesSurviveALogAndStillDecode) {
  can::ImuIncrement m;
  m.time_tag = {123456789012345LL};
  m.delta_theta[2] = -0.0123;
  m.delta_velocity[0] = 0.0981;
  LogRecord r;
  r.interface = "vcan0";
  ASSERT_EQ(can::encode(m, r.frame), can::EncodeStatus::kOk);
  const LogRecord back = parse_ok(format_candump_line(r));
  can::ImuIncrement d;
  ASSERT_EQ(can::decode(back.frame, d), can::DecodeError::kOk);
  EXPECT_EQ(d.time_tag.raw, m.time_tag.raw);
  EXPECT_NEAR(d.delta_theta[2], -0.0123, std::ldexp(1.0, -32));
  EXPECT_NEAR(d.delta_velocity[0], 0.0981, std::ldexp(1.0, -22));
}

}  // namespace
}  // namespace heliest::io

namespace heliest::io {
namespace {

TEST(CaptureWriter, StampsTheSimulationClockAndCountsRefusedAndSaturatedMessages) {
  std::ostringstream out;
  CaptureWriter cap(out, "can0", 1000LL * 1000000000);
  can::ImuIncrement imu;
  imu.delta_theta[0] = 0.002;
  EXPECT_EQ(cap.add(0.01, imu), can::EncodeStatus::kOk);
  can::CompassYaw yaw;
  yaw.yaw = NAN;
  EXPECT_EQ(cap.add(0.02, yaw), can::EncodeStatus::kNotFinite);
  imu.delta_velocity[0] = 5000;  // beyond F@10
  EXPECT_EQ(cap.add(1.5, imu), can::EncodeStatus::kSaturated);
  EXPECT_EQ(cap.frames(), 2U);
  EXPECT_EQ(cap.refused(), 1U);
  EXPECT_EQ(cap.saturated(), 1U);

  std::istringstream in(out.str());
  CandumpReader reader(in);
  LogRecord r;
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.seconds, 1000);
  EXPECT_EQ(r.nanoseconds, 10000000U);
  EXPECT_EQ(r.interface, "can0");
  can::ImuIncrement back;
  ASSERT_EQ(can::decode(r.frame, back), can::DecodeError::kOk);
  EXPECT_EQ(back.delta_theta[0], std::round(0.002 * std::ldexp(1.0, 31)) * std::ldexp(1.0, -31));
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.seconds, 1001);
  EXPECT_EQ(r.nanoseconds, 500000000U);
  EXPECT_FALSE(reader.next(r));
}

}  // namespace
}  // namespace heliest::io

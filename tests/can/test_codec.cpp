// The codec against the C-MIGITS guide: its golden 3500 vector, the checksum rule, the 2-1-4-3 time
// tag order, LSB-exact round trips over every field's full range, saturation, and every error kind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "heliest/can/codec.hpp"
#include "wire_oracle.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::can {
namespace {

using test::all_messages;
using test::build_frame;

// The guide's 3500 message, byte by byte as received.
constexpr std::uint8_t kGolden3500[44] = {
    0xFF, 0x81, 0xAC, 0x0D, 0x10, 0x00, 0x00, 0x80, 0x45, 0xF0, 0x2D, 0x78, 0xBA, 0x33, 0xA0,
    0xFD, 0x7F, 0xD5, 0x02, 0x00, 0x2B, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x31, 0x19,
    0x34, 0x24, 0x00, 0x00, 0x99, 0x19, 0x00, 0x00, 0xF5, 0x6C, 0x37, 0x00, 0xA3, 0xB8};

Frame golden_frame() {
  Frame f;
  f.id = kCanIdSystemStatus;
  f.fd = true;
  f.len = 48;  // 44 bytes padded to the next CAN FD length
  std::memcpy(f.data, kGolden3500, sizeof kGolden3500);
  return f;
}

TEST(CanCodec, GoldenSystemStatusDecodesToTheGuidesValues) {
  const Frame f = golden_frame();
  Header h;
  ASSERT_EQ(check_framing(f, h), DecodeError::kOk);
  EXPECT_EQ(h.message_id, 3500);
  EXPECT_EQ(h.word_count, 16);
  EXPECT_EQ(h.flags, 0x8000);  // ready
  EXPECT_EQ(test::words_of(f.data, 5)[4], 0xF045);   // header checksum
  EXPECT_EQ(test::words_of(f.data, 22)[21], 0xB8A3);  // data checksum

  SystemStatus s;
  std::uint16_t flags = 0;
  ASSERT_EQ(decode(f, s, &flags), DecodeError::kOk);
  EXPECT_EQ(flags, kFlagReady);
  // The guide prints 423759.0223798751 s (16 significant digits): within half its last digit.
  EXPECT_NEAR(s.time_tag.seconds(), 423759.0223798751, 0.5e-10);
  EXPECT_EQ(s.mode, static_cast<std::uint16_t>(NavMode::kInitialization));
  // Expected horizontal position error: raw 0x00002434 at F@15, printed as 0.141418457 m.
  EXPECT_EQ(s.horizontal_error, 0x2434 * std::ldexp(1.0, 15 - 31));
  EXPECT_NEAR(s.horizontal_error, 0.141418457, 0.5e-9);
}

TEST(CanCodec, GoldenSystemStatusReEncodesToTheSameBytes) {
  SystemStatus s;
  ASSERT_EQ(decode(golden_frame(), s), DecodeError::kOk);
  Frame out;
  ASSERT_EQ(encode(s, out), EncodeStatus::kOk);
  EXPECT_EQ(out.id, kCanIdSystemStatus);
  EXPECT_EQ(out.len, 48);
  EXPECT_TRUE(out.fd);
  EXPECT_EQ(std::memcmp(out.data, kGolden3500, sizeof kGolden3500), 0);
  for (int i = 44; i < 48; ++i) EXPECT_EQ(out.data[i], 0) << "padding byte " << i;
}

TEST(CanCodec, TimeTagWordsAreSentInTheOrder2143) {
  // Words 1..4, most significant first, of a tag whose words are all different.
  ImuIncrement m;
  m.time_tag.raw = 0x1111222233334444LL;
  Frame f;
  ASSERT_EQ(encode(m, f), EncodeStatus::kOk);
  const auto w = test::words_of(f.data + 10, 4);
  EXPECT_EQ(w[0], 0x2222);
  EXPECT_EQ(w[1], 0x1111);
  EXPECT_EQ(w[2], 0x4444);
  EXPECT_EQ(w[3], 0x3333);
  ImuIncrement back;
  ASSERT_EQ(decode(f, back), DecodeError::kOk);
  EXPECT_EQ(back.time_tag.raw, m.time_tag.raw);
}

TEST(CanCodec, EveryEncodedFrameHasZeroSumHeaderAndData) {
  heliest_support::Rng rng(7);
  for (const auto& facts : all_messages()) {
    // Random data through decode gives a message of that type; re-encoding must re-checksum.
    Frame in = build_frame(facts.can_id, facts.message_id, kFlagReady,
                           test::random_words(rng, facts.data_words), facts.frame_len);
    Decoded d = decode_any(in);
    ASSERT_EQ(d.error, DecodeError::kOk) << facts.message_id;
    Frame out;
    std::visit([&](const auto& m) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) encode(m, out);
    }, d.message);
    unsigned hs = 0, ds = 0;
    for (auto w : test::words_of(out.data, 5)) hs += w;
    for (auto w : test::words_of(out.data + 10, facts.data_words + 1)) ds += w;
    EXPECT_EQ(hs & 0xFFFF, 0U) << facts.message_id;
    EXPECT_EQ(ds & 0xFFFF, 0U) << facts.message_id;
    EXPECT_EQ(out.len, facts.frame_len) << facts.message_id;
    EXPECT_EQ(out.id, facts.can_id) << facts.message_id;
  }
}

// Every bit pattern of every field is a legal value, so random data words are random messages over
// the full range of each field. decode then encode must give back every byte.
TEST(CanCodec, RandomRawFieldsRoundTripExactlyForEveryMessage) {
  heliest_support::Rng rng(20240611);
  for (const auto& facts : all_messages()) {
    for (int trial = 0; trial < 2000; ++trial) {
      const std::uint16_t flags = static_cast<std::uint16_t>(rng()) & ~kFlagInvalidData;
      const Frame in = build_frame(facts.can_id, facts.message_id, flags,
                                   test::random_words(rng, facts.data_words), facts.frame_len);
      const Decoded d = decode_any(in);
      ASSERT_EQ(d.error, DecodeError::kOk) << facts.message_id;
      Frame out;
      EncodeStatus st = EncodeStatus::kNotFinite;
      std::visit([&](const auto& m) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(m)>, std::monostate>)
          st = encode(m, out, flags);
      }, d.message);
      ASSERT_EQ(st, EncodeStatus::kOk) << facts.message_id;
      ASSERT_EQ(out.len, in.len);
      ASSERT_EQ(std::memcmp(out.data, in.data, in.len), 0)
          << "message " << facts.message_id << " trial " << trial;
    }
  }
}

// Value-level round trip: a uniformly drawn value comes back within half an LSB.
template <class M, class Field>
void check_values(Field field, double lo, double hi, double lsb, const char* what) {
  heliest_support::Rng rng(99);
  const auto u = [&](heliest_support::Rng& g) { return g.uniform(lo, hi); };
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    M m;
    const double v = u(rng);
    field(m) = v;
    Frame f;
    ASSERT_EQ(encode(m, f), EncodeStatus::kOk) << what << " " << v;
    M back;
    ASSERT_EQ(decode(f, back), DecodeError::kOk);
    worst = std::max(worst, std::abs(field(back) - v));
  }
  // Half an LSB, plus the rounding of the radian <-> semicircle conversion (a few ulps of pi).
  EXPECT_LE(worst, 0.5 * lsb * (1 + 1e-6) + 8e-16) << what;
}

TEST(CanCodec, ValuesRoundTripWithinHalfAnLsbOverEachFieldsRange) {
  const double semi = pi * std::ldexp(1.0, -31);  // F@0 semicircles, in radians
  const double lsb0 = std::ldexp(1.0, -31), lsb10 = std::ldexp(1.0, -21), lsb15 = std::ldexp(1.0, -16);
  check_values<ImuIncrement>([](auto& m) -> double& { return m.delta_theta[1]; }, -1, 1 - lsb0, lsb0, "dtheta");
  check_values<ImuIncrement>([](auto& m) -> double& { return m.delta_velocity[2]; }, -1024, 1024 - lsb10, lsb10, "dv");
  check_values<NavSolution>([](auto& m) -> double& { return m.latitude; }, -pi, pi - semi, semi, "lat");
  check_values<NavSolution>([](auto& m) -> double& { return m.longitude; }, -pi, pi - semi, semi, "lon");
  check_values<NavSolution>([](auto& m) -> double& { return m.altitude; }, -32768, 32768 - lsb15, lsb15, "alt");
  check_values<NavSolution>([](auto& m) -> double& { return m.velocity_up; }, -1024, 1024 - lsb10, lsb10, "vu");
  check_values<NavSolution>([](auto& m) -> double& { return m.heading; }, -pi, pi - semi, semi, "heading");
  check_values<CompassYaw>([](auto& m) -> double& { return m.yaw; }, -pi, pi - semi, semi, "yaw");
  check_values<Inclinometers>([](auto& m) -> double& { return m.pitch; }, -pi, pi - semi, semi, "pitch");
  check_values<GpsFix>([](auto& m) -> double& { return m.altitude; }, -32768, 32768 - lsb15, lsb15, "gps alt");
  check_values<SystemStatus>([](auto& m) -> double& { return m.velocity_error; }, -1024, 1024 - lsb10, lsb10, "verr");
}

// The raw inputs' scalings (issue 12): a 16 g accelerometer, a 2000 deg/s gyro and a +-16 gauss
// magnetometer fit without saturating, and every value comes back within half an LSB.
TEST(CanCodec, RawSensorFieldsRoundTripWithinHalfAnLsbOverTheirSensorsRanges) {
  const double lsb4 = std::ldexp(1.0, 4 - 31), lsb6 = std::ldexp(1.0, 6 - 31), lsb8 = std::ldexp(1.0, 8 - 31);
  const double lsb10 = std::ldexp(1.0, -21), lsb15 = std::ldexp(1.0, -16);
  const double g16 = 16 * 9.80665, dps2000 = 2000 * pi / 180;
  check_values<AccelerometerVector>([](auto& m) -> double& { return m.specific_force[0]; }, -g16, g16, lsb8, "accel");
  check_values<MagnetometerVector>([](auto& m) -> double& { return m.field[2]; }, -16, 16 - lsb4, lsb4, "mag");
  check_values<GpsAccuracy>([](auto& m) -> double& { return m.horizontal; }, 0, 1000, lsb15, "h acc");
  check_values<GpsAccuracy>([](auto& m) -> double& { return m.vertical; }, 0, 1000, lsb15, "v acc");
  check_values<GpsVelocity>([](auto& m) -> double& { return m.velocity_down; }, -500, 500, lsb10, "vd");
  check_values<GpsVelocity>([](auto& m) -> double& { return m.accuracy; }, 0, 100, lsb10, "vel acc");
  check_values<ImuRate>([](auto& m) -> double& { return m.rate[1]; }, -dps2000, dps2000, lsb6, "gyro");
  check_values<ImuRate>([](auto& m) -> double& { return m.specific_force[2]; }, -g16, g16, lsb8, "imu accel");
}

// Each raw field at the word docs/can-frames.md gives it (byte 10 + 2 x (word - 6)), as the count
// derived by hand from its F@S scaling (LSB 2^(S-31)).
TEST(CanCodec, RawSensorFieldsSitAtTheirDocumentedWords) {
  Frame f;
  AccelerometerVector a;
  a.specific_force[1] = -9.75;  // F@8: -9.75 x 2^23
  ASSERT_EQ(encode(a, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x102U);
  EXPECT_EQ(test::le_i32(f, 22), -81788928);  // words 12-13
  MagnetometerVector m;
  m.field[0] = 0.5;  // F@4: 0.5 x 2^27
  ASSERT_EQ(encode(m, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x103U);
  EXPECT_EQ(test::le_i32(f, 18), 67108864);  // words 10-11
  GpsAccuracy acc;
  acc.horizontal = 2.5;  // F@15: 2.5 x 2^16
  acc.vertical = 7.0;
  ASSERT_EQ(encode(acc, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x106U);
  EXPECT_EQ(test::le_i32(f, 18), 163840);
  EXPECT_EQ(test::le_i32(f, 22), 458752);
  GpsVelocity v;
  v.velocity_down = -1.25;  // F@10: -1.25 x 2^21
  v.accuracy = 0.5;
  ASSERT_EQ(encode(v, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x107U);
  EXPECT_EQ(test::le_i32(f, 26), -2621440);  // words 14-15
  EXPECT_EQ(test::le_i32(f, 30), 1048576);   // words 16-17
  ImuRate r;
  r.rate[2] = 32.0;            // F@6: 32 x 2^25 = 2^30
  r.specific_force[0] = 1.0;   // F@8: 2^23
  ASSERT_EQ(encode(r, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x101U);
  EXPECT_EQ(test::le_i32(f, 26), 1073741824);  // words 14-15
  EXPECT_EQ(test::le_i32(f, 30), 8388608);     // words 16-17
}

TEST(CanCodec, TimeTagSecondsRoundTripWithinHalfAnLsb) {
  heliest_support::Rng rng(5);
  const auto u = [&](heliest_support::Rng& g) { return g.uniform(-1048576.0, 1048576.0); };
  for (int i = 0; i < 20000; ++i) {
    const double s = (i % 2) ? u(rng) : u(rng) * 1e-6;  // large and small tags
    const auto t = TimeTag::from_seconds(s);
    ASSERT_FALSE(t.saturated);
    ImuIncrement m;
    m.time_tag.raw = t.raw;
    Frame f;
    encode(m, f);
    ImuIncrement back;
    ASSERT_EQ(decode(f, back), DecodeError::kOk);
    // Exact counts; in seconds within half an LSB plus the double's own rounding of the count.
    EXPECT_EQ(back.time_tag.raw, t.raw);
    EXPECT_LE(std::abs(back.time_tag.seconds() - s), 0.5 * TimeTag::kLsb + std::abs(s) * 1.2e-16);
  }
}

TEST(CanCodec, OutOfRangeValuesSaturateAndSaySo) {
  ImuIncrement m;
  m.delta_theta[0] = 1.0;         // 2^0: one LSB past the top of F@0
  m.delta_velocity[1] = -5000.0;  // below -2^10
  Frame f;
  EXPECT_EQ(encode(m, f), EncodeStatus::kSaturated);
  EXPECT_EQ(test::le_i32(f, 18), 2147483647);
  EXPECT_EQ(test::le_i32(f, 34), -2147483647 - 1);
  ImuIncrement back;
  ASSERT_EQ(decode(f, back), DecodeError::kOk);
  EXPECT_EQ(back.delta_theta[0], 1.0 - std::ldexp(1.0, -31));
  EXPECT_EQ(back.delta_velocity[1], -1024.0);

  // The largest value inside the range is not saturated; half an LSB above it is.
  ImuIncrement edge;
  edge.delta_velocity[0] = 1024.0 - std::ldexp(1.0, -21);
  EXPECT_EQ(encode(edge, f), EncodeStatus::kOk);
  edge.delta_velocity[0] = 1024.0 - std::ldexp(1.0, -22);
  EXPECT_EQ(encode(edge, f), EncodeStatus::kSaturated);

  NavSolution n;
  n.latitude = 4.0;  // beyond pi: not an angle on a circle, so saturated
  EXPECT_EQ(encode(n, f), EncodeStatus::kSaturated);
  SystemStatus s;
  s.time_tag = {};
  s.horizontal_error = 1e9;
  EXPECT_EQ(encode(s, f), EncodeStatus::kSaturated);
  EXPECT_EQ(TimeTag::from_seconds(2e6).saturated, true);
  EXPECT_EQ(TimeTag::from_seconds(2e6).raw, INT64_MAX);
}

TEST(CanCodec, CircularAnglesWrapInsteadOfSaturating) {
  CompassYaw y;
  y.yaw = 3.5;  // rad, past pi
  Frame f;
  ASSERT_EQ(encode(y, f), EncodeStatus::kOk);
  CompassYaw back;
  ASSERT_EQ(decode(f, back), DecodeError::kOk);
  EXPECT_NEAR(back.yaw, 3.5 - 2 * pi, 2e-9);
  y.yaw = pi;  // +pi is the same direction as -pi, the format's lowest value
  ASSERT_EQ(encode(y, f), EncodeStatus::kOk);
  EXPECT_EQ(test::le_i32(f, 18), -2147483647 - 1);
  y.yaw = -7 * pi / 2;  // -630 degrees = +90 degrees
  ASSERT_EQ(encode(y, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, back), DecodeError::kOk);
  EXPECT_NEAR(back.yaw, pi / 2, 2e-9);
}

TEST(CanCodec, NonFiniteValuesAreRefused) {
  Inclinometers m;
  m.pitch = std::nan("");
  Frame f;
  EXPECT_EQ(encode(m, f), EncodeStatus::kNotFinite);
  EXPECT_EQ(f.len, 0);
  NavSolution n;
  n.velocity_east = INFINITY;
  EXPECT_EQ(encode(n, f), EncodeStatus::kNotFinite);
}

class CanCodecErrors : public ::testing::Test {
 protected:
  Frame valid() {
    ImuIncrement m;
    m.delta_theta[0] = 0.001;
    Frame f;
    encode(m, f);
    return f;
  }
};

TEST_F(CanCodecErrors, EachKindIsNamed) {
  heliest_support::Rng rng(3);
  const auto data16 = test::random_words(rng, 16);
  Frame f = valid();
  f.fd = false;
  f.len = 8;
  EXPECT_EQ(decode_any(f).error, DecodeError::kNotFd);

  f = valid();
  f.len = 8;
  EXPECT_EQ(decode_any(f).error, DecodeError::kTooShort);

  f = valid();
  f.data[1] = 0x80;
  EXPECT_EQ(decode_any(f).error, DecodeError::kBadSync);

  f = valid();
  f.data[8] ^= 0x01;
  EXPECT_EQ(decode_any(f).error, DecodeError::kBadHeaderChecksum);

  f = valid();
  f.len = 64;
  EXPECT_EQ(decode_any(f).error, DecodeError::kWrongLength);
  f = build_frame(0x100, 3502, kFlagReady, test::random_words(rng, 27), 64);  // N too large for FD
  EXPECT_EQ(decode_any(f).error, DecodeError::kWrongLength);

  f = valid();
  f.data[20] ^= 0x10;
  EXPECT_EQ(decode_any(f).error, DecodeError::kBadDataChecksum);

  f = build_frame(0x100, 3999, kFlagReady, data16, 48);
  EXPECT_EQ(decode_any(f).error, DecodeError::kUnknownMessage);

  f = valid();
  f.id = 0x101;
  EXPECT_EQ(decode_any(f).error, DecodeError::kIdMismatch);
  f.id = 0x100 | kEffFlag;
  EXPECT_EQ(decode_any(f).error, DecodeError::kIdMismatch);

  f = build_frame(0x100, 3502, kFlagReady, test::random_words(rng, 14), 48);  // 40 bytes -> 48
  EXPECT_EQ(decode_any(f).error, DecodeError::kWrongWordCount);

  f = build_frame(0x100, 3502, kFlagReady | kFlagInvalidData, data16, 48);
  Decoded d = decode_any(f);
  EXPECT_EQ(d.error, DecodeError::kInvalidData);
  ASSERT_TRUE(std::holds_alternative<ImuIncrement>(d.message));  // fields still there
  EXPECT_EQ(std::get<ImuIncrement>(d.message).delta_theta[0], test::le_i32(f, 18) * std::ldexp(1.0, -31));

  ImuIncrement wrong_type_check;
  EXPECT_EQ(decode(golden_frame(), wrong_type_check), DecodeError::kUnknownMessage);
}

TEST_F(CanCodecErrors, EverySingleBitFlipInTheMessageIsRejected) {
  const Frame good = valid();
  for (int byte = 0; byte < 44; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Frame f = good;
      f.data[byte] = static_cast<std::uint8_t>(f.data[byte] ^ (1U << bit));
      EXPECT_NE(decode_any(f).error, DecodeError::kOk) << "byte " << byte << " bit " << bit;
    }
  }
}

TEST_F(CanCodecErrors, CountsTallyAMixedStreamPerKind) {
  // A stream with known numbers of each fault; the counts must match what was injected.
  heliest_support::Rng rng(11);
  ErrorCounts counts;
  int expected_ok = 0, expected_sync = 0, expected_data = 0, expected_len = 0;
  for (int i = 0; i < 1000; ++i) {
    Frame f = valid();
    switch (rng() % 4) {
      case 0: ++expected_ok; break;
      case 1: f.data[0] = 0x00; ++expected_sync; break;
      case 2: f.data[30] ^= 0x40; ++expected_data; break;
      case 3: f.len = 32; ++expected_len; break;
    }
    decode_counted(f, counts);
  }
  EXPECT_EQ(counts.decoded(), static_cast<std::uint64_t>(expected_ok));
  EXPECT_EQ(counts[DecodeError::kBadSync], static_cast<std::uint64_t>(expected_sync));
  EXPECT_EQ(counts[DecodeError::kBadDataChecksum], static_cast<std::uint64_t>(expected_data));
  EXPECT_EQ(counts[DecodeError::kWrongLength], static_cast<std::uint64_t>(expected_len));
  EXPECT_EQ(counts.rejected(), static_cast<std::uint64_t>(1000 - expected_ok));
}

TEST_F(CanCodecErrors, RandomGarbageNeverDecodesAsOkUnlessWellFormed) {
  // Random bytes with a random length: the decoder must not crash (ASan/UBSan builds check
  // memory), and whatever it accepts must satisfy the checksum rule by the oracle's arithmetic.
  heliest_support::Rng rng(13);
  for (int i = 0; i < 100000; ++i) {
    Frame f;
    f.fd = rng() & 1;
    f.len = static_cast<std::uint8_t>(rng() % 65);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    if (i % 3 == 0) { f.data[0] = 0xFF; f.data[1] = 0x81; }
    const Decoded d = decode_any(f);
    if (d.error == DecodeError::kOk) {
      unsigned s = 0;
      for (auto w : test::words_of(f.data, 5)) s += w;
      EXPECT_EQ(s & 0xFFFF, 0U);
    }
  }
}

TEST(CanCodec, DecodeErrorNamesAreDistinct) {
  for (std::size_t a = 0; a < kDecodeErrorKinds; ++a)
    for (std::size_t b = a + 1; b < kDecodeErrorKinds; ++b) {
      EXPECT_STRNE(to_string(static_cast<DecodeError>(a)), to_string(static_cast<DecodeError>(b)));
      EXPECT_STRNE(short_name(static_cast<DecodeError>(a)), short_name(static_cast<DecodeError>(b)));
    }
}

}  // namespace
}  // namespace heliest::can

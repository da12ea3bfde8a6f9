// heliest's estimator status as a 3500 (io/system_status.hpp): every combination of sensor
// health and filter flags survives encode -> frame -> decode, and sits at the documented bits of
// the validity word on the wire (word 11: bytes 20-21, read here straight from the frame bytes).

#include <gtest/gtest.h>

#include <cmath>

#include "heliest/can/codec.hpp"
#include "io/system_status.hpp"

namespace {

using namespace heliest;
using namespace heliest::can;
using heliest::io::system_status;

void set_health(SensorStatus& s, int code) {
  s.timed_out = code == 1;
  s.failed = code == 2;
  s.is_stuck = code == 3;
}

std::uint16_t wire_word(const Frame& f, int word) {  // 1-based word number, little-endian
  return static_cast<std::uint16_t>(f.data[2 * (word - 1)] | f.data[2 * (word - 1) + 1] << 8);
}

TEST(EstimatorStatus, EveryHealthCombinationRoundTrips) {
  int cases = 0;
  for (int inc = 0; inc < 4; ++inc)
    for (int cmp = 0; cmp < 4; ++cmp)
      for (int gps = 0; gps < 4; ++gps)
        for (int f = 0; f < 16; ++f) {
          Estimate<float> e;
          e.mode = EstimatorMode::navigating;
          set_health(e.inclinometer, inc);
          set_health(e.compass, cmp);
          set_health(e.gps, gps);
          e.imu.timed_out = f & 8;
          e.flags_latched = (f & 1 ? flag_imu_saturated : 0u) | (f & 2 ? flag_covariance_repaired : 0u) |
                    (f & 4 ? flag_attitude_reset : 0u);
          e.gps.fused = 70000u + unsigned(cases);  // wraps modulo 2^16 on the wire
          e.translation_variance << 0.09f, 0.16f, 0.25f, 0.01f, 0.04f, 0.04f;
          e.time_us = 123500000;  // 123.5 s: exactly 123.5 * 2^43 counts on the wire
          const SystemStatus s = system_status(e, 9);
          EXPECT_EQ(s.time_tag.raw, std::int64_t{247} << 42);
          Frame fr;
          ASSERT_EQ(encode(s, fr), EncodeStatus::kOk);
          const Decoded d = decode_any(fr);
          ASSERT_EQ(d.error, DecodeError::kOk);
          const auto& r = std::get<SystemStatus>(d.message);
          const std::uint16_t w = wire_word(fr, 11);
          EXPECT_EQ(r.validity, w);
          EXPECT_EQ(int(sensor_health(w, kValidInclinometerHealthShift)), inc);
          EXPECT_EQ(int(sensor_health(w, kValidCompassHealthShift)), cmp);
          EXPECT_EQ(int(sensor_health(w, kValidGpsHealthShift)), gps);
          EXPECT_EQ((w >> 8) & 3, inc);
          EXPECT_EQ((w >> 10) & 3, cmp);
          EXPECT_EQ((w >> 12) & 3, gps);
          EXPECT_EQ(bool(w & (1u << 7)), bool(f & 1));
          EXPECT_EQ(bool(w & (1u << 14)), bool(f & 2));
          EXPECT_EQ(bool(w & (1u << 15)), bool(f & 4));
          EXPECT_EQ(bool(w & 1u), gps == 0);            // GPS measurement available
          EXPECT_EQ(bool(w & 2u), !(f & 8));            // INS measurement available
          EXPECT_EQ(bool(w & (1u << 5)), inc >= 2 || cmp >= 2 || gps >= 2 || (f & 8));  // BIT failure
          EXPECT_EQ(w & 0x58u, 0u);                     // GPS data late, GPS time, timemark, constellation: not known
          EXPECT_EQ(wire_word(fr, 10), 7);              // air navigation
          EXPECT_EQ(r.mode, 7);
          EXPECT_EQ(r.svs_tracked, 9);
          EXPECT_EQ(r.position_measurements, (70000u + unsigned(cases)) % 65536u);
          // sqrt(0.09 + 0.16) = 0.5 m, sqrt(0.25) = 0.5 m, sqrt(0.09) = 0.3 m/s, to the F@15 / F@10 LSB.
          EXPECT_NEAR(r.horizontal_error, 0.5, 1e-6 + std::ldexp(1.0, 15 - 31));
          EXPECT_NEAR(r.vertical_error, 0.5, 1e-6 + std::ldexp(1.0, 15 - 31));
          EXPECT_NEAR(r.velocity_error, 0.3, 1e-6 + std::ldexp(1.0, 10 - 31));
          ++cases;
        }
  EXPECT_EQ(cases, 1024);
}

TEST(EstimatorStatus, ModesAndNoErrorsBeforeNavigating) {
  Estimate<double> e;
  e.translation_variance.setConstant(1.0);
  EXPECT_EQ(system_status(e).mode, 2);  // initialization
  EXPECT_EQ(system_status(e).horizontal_error, 0.0);
  e.mode = EstimatorMode::waiting_for_position;
  EXPECT_EQ(system_status(e).mode, 4);  // fine alignment
  // A fresh estimate: every sensor timed out, no GPS measurement, BIT failure (IMU silent).
  const std::uint16_t w = system_status(e).validity;
  EXPECT_EQ(w & 3u, 0u);
  EXPECT_TRUE(w & (1u << 5));
  EXPECT_EQ(int(sensor_health(w, kValidGpsHealthShift)), int(SensorHealthCode::kTimedOut));
}

}  // namespace

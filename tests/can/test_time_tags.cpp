// Time-tag checks on a message stream: backwards and repeated tags rejected, gaps in the increments
// counted with the number lost (at the interval given, or learnt at any IMU rate), the GPS week
// rollover unwrapped, all in integer microseconds; TimeTag <-> microseconds against 128-bit arithmetic.
#include <gtest/gtest.h>

#include "heliest/can/time_tags.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace heliest::can {
namespace {

ImuIncrement imu_at(double s) {
  ImuIncrement m;
  m.time_tag.raw = TimeTag::from_seconds(s).raw;
  return m;
}

ImuIncrement imu_at_us(TimeUs t) {
  ImuIncrement m;
  m.time_tag = TimeTag::from_us(t);
  return m;
}

// The oracle: round(raw 10^6 / 2^43), ties up, in 128-bit integers (floor division for negatives).
__extension__ typedef __int128 Int128;
TimeUs us_oracle(std::int64_t raw) {
  const Int128 num = static_cast<Int128>(raw) * 1000000 + (static_cast<Int128>(1) << 42);
  Int128 q = num / (static_cast<Int128>(1) << 43);
  if (num % (static_cast<Int128>(1) << 43) < 0) --q;
  return static_cast<TimeUs>(q);
}

TEST(TimeTags, MicrosecondsFromTheRawTagMatch128BitArithmetic) {
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  std::vector<std::int64_t> raws = {0, 1, -1, (std::int64_t{1} << 42), (std::int64_t{1} << 42) - 1,
                                    std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min(),
                                    TimeTag::from_seconds(604799.99).raw, TimeTag::from_seconds(-0.5).raw};
  for (int i = 0; i < 100000; ++i) {  // splitmix64 raw counts over the whole range
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    raws.push_back(static_cast<std::int64_t>(z ^ (z >> 31)) >> (i % 40));
  }
  for (const std::int64_t raw : raws) {
    TimeTag t;
    t.raw = raw;
    ASSERT_EQ(t.to_us(), us_oracle(raw)) << raw;
  }
}

TEST(TimeTags, MicrosecondsRoundTripThroughTheTag) {
  for (TimeUs t : {TimeUs{0}, TimeUs{1}, TimeUs{-1}, TimeUs{999999}, TimeUs{-1000001}, TimeUs{604799999999},
                   TimeUs{123456789}, (TimeUs{1} << 20) * us_per_second - 1})
    EXPECT_EQ(TimeTag::from_us(t).to_us(), t) << t;
  for (TimeUs t = -3000000; t < 3000000; t += 997) ASSERT_EQ(TimeTag::from_us(t).to_us(), t) << t;
  // And the tag is the nearest count: within half a count of t * 2^43 / 10^6.
  for (TimeUs t : {TimeUs{1}, TimeUs{333333}, TimeUs{604800000000}}) {
    const double exact = static_cast<double>(t) * 8796093022208.0 / 1e6;
    EXPECT_LE(std::abs(static_cast<double>(TimeTag::from_us(t).raw) - exact), 0.5 + exact * 1e-15) << t;
  }
}

TEST(TimeTags, TheIncrementIntervalIsLearntAtAnyRate) {
  for (const TimeUs period : {TimeUs{5000}, TimeUs{20000}}) {  // 200 Hz and 50 Hz
    TimeTagMonitor mon;
    TimeUs t = 0;
    // Drop increments 10-12 (3 lost) after the interval is known.
    for (int k = 0; k < 100; ++k) {
      if (k >= 10 && k <= 12) continue;
      const TimeCheck c = mon.check(imu_at_us(50000000 + k * period), &t);
      EXPECT_EQ(c, k == 13 ? TimeCheck::kGap : TimeCheck::kOk) << period << " " << k;
      EXPECT_EQ(t, 50000000 + k * period);
    }
    EXPECT_EQ(mon.increment_period_us(), period);
    EXPECT_EQ(mon.stats().gaps, 1U) << period;
    EXPECT_EQ(mon.stats().missing_increments, 3U) << period;
  }
}

TEST(TimeTags, A100HzStreamIsAcceptedWithoutGaps) {
  TimeTagMonitor mon;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(mon.check(imu_at(50 + 0.01 * k)), TimeCheck::kOk);
  EXPECT_EQ(mon.stats().accepted, 1000U);
  EXPECT_EQ(mon.stats().gaps, 0U);
}

TEST(TimeTags, MissingIncrementsAreCountedExactly) {
  TimeTagMonitor mon;
  // Drop increments 10-12 (3 lost) and 40-49 (10 lost) from 100 at 100 Hz.
  for (int k = 0; k < 100; ++k) {
    if ((k >= 10 && k <= 12) || (k >= 40 && k <= 49)) continue;
    const TimeCheck c = mon.check(imu_at(7 + 0.01 * k));
    if (k == 13 || k == 50) {
      EXPECT_EQ(c, TimeCheck::kGap) << k;
    } else {
      EXPECT_EQ(c, TimeCheck::kOk) << k;
    }
  }
  EXPECT_EQ(mon.stats().gaps, 2U);
  EXPECT_EQ(mon.stats().missing_increments, 13U);
  EXPECT_EQ(mon.stats().accepted, 87U);
}

TEST(TimeTags, BackwardsAndRepeatedTagsAreRejectedPerKind) {
  TimeTagMonitor mon;
  EXPECT_EQ(mon.check(imu_at(10.00)), TimeCheck::kOk);
  EXPECT_EQ(mon.check(imu_at(10.01)), TimeCheck::kOk);
  EXPECT_EQ(mon.check(imu_at(10.01)), TimeCheck::kRepeated);
  EXPECT_EQ(mon.check(imu_at(9.5)), TimeCheck::kBackwards);
  EXPECT_EQ(mon.check(imu_at(10.02)), TimeCheck::kOk);  // the stream goes on
  // Another kind keeps its own history: a compass tag earlier than the last increment is fine.
  CompassYaw y;
  y.time_tag.raw = TimeTag::from_seconds(9.0).raw;
  EXPECT_EQ(mon.check(AnyMessage(y)), TimeCheck::kOk);
  EXPECT_EQ(mon.check(AnyMessage(y)), TimeCheck::kRepeated);
  EXPECT_EQ(mon.stats().backwards, 1U);
  EXPECT_EQ(mon.stats().repeated, 2U);
  EXPECT_EQ(mon.stats().accepted, 4U);
}

TEST(TimeTags, TheGpsWeekRolloverIsUnwrapped) {
  TimeTagMonitor mon;
  TimeUs t = 0;
  const TimeUs start = TimeTagMonitor::kWeek - 50000;
  for (int k = 0; k < 10; ++k) {
    // Time of week: 604799.95 ... 604799.99, then 0.00 ... 0.04, exactly in microseconds.
    TimeUs tow = start + 10000 * k;
    if (tow >= TimeTagMonitor::kWeek) tow -= TimeTagMonitor::kWeek;
    ASSERT_EQ(mon.check(imu_at_us(tow), &t), TimeCheck::kOk) << k;
    EXPECT_EQ(t, start + 10000 * k) << k;
  }
  EXPECT_EQ(mon.stats().week_rollovers, 1U);
  EXPECT_EQ(mon.stats().gaps, 0U);
}

TEST(TimeTags, AJumpBackMidWeekIsNotARollover) {
  TimeTagMonitor mon;
  EXPECT_EQ(mon.check(imu_at(300000.0)), TimeCheck::kOk);
  EXPECT_EQ(mon.check(imu_at(10.0)), TimeCheck::kBackwards);
  EXPECT_EQ(mon.stats().week_rollovers, 0U);
}

}  // namespace
}  // namespace heliest::can

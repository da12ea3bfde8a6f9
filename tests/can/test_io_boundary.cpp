// The io boundary (src/io/): message -> sample (EstimatorInput, times in integer microseconds, the
// IMU interval from its own stamps), the loop heliest-run and heliest-soak share (EstimatorLoop:
// one step per increment, 3501 at the publish rate on the time stamps at any IMU rate), Estimate ->
// 3501 and Estimate -> CSV (one schema). Oracles: hand-derived counts and times, the codec's
// decode of what was sent, and the CSV parsed back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "can/message_source.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/estimator/estimator.hpp"
#include "io/estimate_csv.hpp"
#include "io/estimator_input.hpp"
#include "io/estimator_loop.hpp"
#include "io/nav_solution.hpp"
#include "io/origin.hpp"
#include "support.hpp"
#include "support/text.hpp"

namespace heliest::test {
namespace {

// Records what the boundary pushes (the Estimator's push interface, nothing more).
struct RecordingEstimator {
  std::vector<ImuSample<double>> imu;
  std::vector<InclinometerSample<double>> inc;
  std::vector<CompassSample<double>> cmp;
  std::vector<GpsSample<double>> gps;
  Estimate<double> e;
  bool push(const ImuSample<double>& s) { return imu.push_back(s), true; }
  bool push(const InclinometerSample<double>& s) { return inc.push_back(s), true; }
  bool push(const CompassSample<double>& s) { return cmp.push_back(s), true; }
  bool push(const GpsSample<double>& s) { return gps.push_back(s), true; }
  const Estimate<double>& estimate() const { return e; }
};

can::ImuIncrement increment(double dtheta_x) {
  can::ImuIncrement m;
  m.delta_theta[0] = dtheta_x;
  m.delta_velocity[2] = -g0 * 0.01;
  return m;
}

TEST(EstimatorInput, MessagesBecomeSamplesWithTheirTimes) {
  RecordingEstimator est;
  const io::Geodetic origin{34 * deg, -118 * deg, 60};
  io::EstimatorInput in(origin);
  EXPECT_EQ(in.push(est, increment(0.001), 1000000), io::InputKind::kImu);
  EXPECT_EQ(in.push(est, increment(0.002), 1005000), io::InputKind::kImu);  // 200 Hz
  can::Inclinometers inc;
  inc.roll = 0.1, inc.pitch = -0.2;
  EXPECT_EQ(in.push(est, inc, 1004000), io::InputKind::kInclinometer);
  can::CompassYaw y;
  y.yaw = 1.5;
  EXPECT_EQ(in.push(est, y, 1003000), io::InputKind::kCompass);
  can::GpsFix fix;
  fix.latitude = origin.latitude + 1e-6;  // 1 urad north: about 6.35 m (meridian radius there)
  fix.longitude = origin.longitude;
  fix.altitude = 70;
  fix.quality = static_cast<std::uint16_t>(can::FixQuality::kDifferential);
  EXPECT_EQ(in.push(est, fix, 900000), io::InputKind::kGps);
  fix.quality = static_cast<std::uint16_t>(can::FixQuality::kNone);
  EXPECT_EQ(in.push(est, fix, 950000), io::InputKind::kNoFix);
  EXPECT_EQ(in.push(est, can::SystemStatus{}, 960000), io::InputKind::kNotInput);

  ASSERT_EQ(est.imu.size(), 2U);
  EXPECT_EQ(est.imu[0].time_us, 1000000U);
  EXPECT_EQ(est.imu[0].dt, 0.0);  // no interval measured yet: the configured period
  EXPECT_EQ(est.imu[1].time_us, 1005000U);
  EXPECT_NEAR(est.imu[1].dt, 0.005, 1e-15);  // from the stamps
  EXPECT_EQ(est.imu[1].delta_theta.x(), 0.002);
  EXPECT_EQ(est.imu[1].delta_velocity.z(), -g0 * 0.01);
  ASSERT_EQ(est.inc.size(), 1U);
  EXPECT_EQ(est.inc[0].time_us, 1004000U);
  EXPECT_EQ(est.inc[0].roll, 0.1);
  EXPECT_EQ(est.inc[0].pitch, -0.2);
  ASSERT_EQ(est.cmp.size(), 1U);
  EXPECT_EQ(est.cmp[0].yaw, 1.5);
  ASSERT_EQ(est.gps.size(), 1U);
  EXPECT_EQ(est.gps[0].time_us, 900000U);
  // Meridian radius of curvature at 34 deg (WGS-84): M = a (1 - e2) / (1 - e2 sin^2)^1.5.
  const double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f), s = std::sin(34 * deg);
  const double m = a * (1 - e2) / std::pow(1 - e2 * s * s, 1.5);
  EXPECT_NEAR(est.gps[0].position.x(), (m + 60) * 1e-6, 1e-4);
  EXPECT_NEAR(est.gps[0].position.y(), 0, 1e-6);
  EXPECT_NEAR(est.gps[0].position.z(), -10, 1e-4);
  const io::InputCounts& c = in.counts();
  EXPECT_EQ(c.imu, 2U);
  EXPECT_EQ(c.inclinometer + c.compass + c.gps + c.no_fix + c.not_inputs, 5U);
  EXPECT_EQ(in.imu_period_us(), 5000);
}

TEST(EstimatorInput, TheImuIntervalIsTheShortestBetweenStampsAtAnyRate) {
  for (const TimeUs period : {TimeUs{5000}, TimeUs{10000}, TimeUs{20000}}) {
    RecordingEstimator est;
    io::EstimatorInput in;
    TimeUs t = 7000000;
    for (int k = 0; k < 50; ++k) {
      in.push(est, increment(0), t);
      t += k == 20 ? 4 * period : period;  // three increments lost once: not the interval
    }
    EXPECT_EQ(in.imu_period_us(), period);
    EXPECT_NEAR(est.imu.back().dt, seconds(period), 1e-15);
    EXPECT_NEAR(est.imu[21].dt, seconds(period), 1e-15);  // after the loss: one interval, not four
  }
  // A jittery clock: each increment covers its own interval.
  RecordingEstimator est;
  io::EstimatorInput in;
  const TimeUs stamps[] = {1000000, 1010000, 1019800, 1030100, 1040000};
  for (TimeUs t : stamps) in.push(est, increment(0), t);
  EXPECT_EQ(in.imu_period_us(), 9800);
  for (int k = 1; k < 5; ++k) EXPECT_NEAR(est.imu[k].dt, seconds(stamps[k] - stamps[k - 1]), 1e-15) << k;
}

// The soak's in-memory bus: a capture stream that is read to its end, filled again and read on,
// every line counted once; times in microseconds (tag -> time_us, log timestamp -> receive_us).
TEST(CaptureStream, ReadsOnAfterItsEndAsTheCallerFillsIt) {
  std::stringstream bus;
  const auto src = io::open_capture_stream(bus);
  io::CandumpWriter w(bus, 6);
  auto put = [&](TimeUs tag, std::int64_t stamp_ns) {
    can::ImuIncrement m;
    m.time_tag = can::TimeTag::from_us(tag);
    can::Frame f;
    ASSERT_EQ(can::encode(m, f), can::EncodeStatus::kOk);
    w.write(stamp_ns, "can0", f);
  };
  put(1000000, 1700000000000000000);
  put(1010000, 1700000000010000000);
  io::Sample s;
  ASSERT_EQ(src->next(s), io::SourceStatus::kSample);
  EXPECT_EQ(s.time_us, 1000000);
  EXPECT_EQ(s.receive_us, 1700000000000000);
  ASSERT_EQ(src->next(s), io::SourceStatus::kSample);
  EXPECT_EQ(s.time_us, 1010000);
  EXPECT_EQ(src->next(s), io::SourceStatus::kEnd);
  bus.clear();
  bus.str(std::string());
  bus << "garbage\n";
  put(1030000, 1700000000030000000);  // one increment lost in between
  ASSERT_EQ(src->next(s), io::SourceStatus::kSample);
  EXPECT_EQ(s.time_us, 1030000);
  EXPECT_EQ(s.receive_us, 1700000000030000);
  EXPECT_EQ(src->next(s), io::SourceStatus::kEnd);
  const io::SourceStats& st = src->stats();
  EXPECT_EQ(st.lines, 4U);
  EXPECT_EQ(st.malformed_lines, 1U);
  EXPECT_EQ(st.frames_read, 3U);
  EXPECT_EQ(st.decode.decoded(), 3U);
  EXPECT_EQ(st.time.accepted, 3U);
  EXPECT_EQ(st.time.missing_increments, 1U);
}

TEST(Origin, TheOneParserTakesLatLonAltInDegrees) {
  const auto o = io::parse_origin_deg("34.0205,-118.2856,60");
  ASSERT_TRUE(o);
  EXPECT_EQ((*o)[0], 34.0205);
  EXPECT_EQ((*o)[1], -118.2856);
  EXPECT_EQ((*o)[2], 60.0);
  for (const char* bad : {"91,0,0", "0,181,0", "0,0", "0,0,0,", "0,0,nan", "a,b,c", ""})
    EXPECT_FALSE(io::parse_origin_deg(bad)) << bad;
}

// The loop on a real Estimator started at a known state, at IMU rate `hz` for `seconds`: counts the
// 3501 frames sent and checks their time tags.
struct Published {
  std::vector<TimeUs> times;
  std::uint64_t steps = 0;
};

Published run_loop(int hz, double seconds_run, double publish_hz) {
  Estimator<double> est;
  EXPECT_EQ(est.initialise(Quaternion<double>(), Vector3<double>::Zero()), Status::ok);
  Published p;
  io::EstimatorLoop<Estimator<double>>::Send send = [&p](const can::Frame& f, TimeUs t) {
    const can::Decoded d = can::decode_any(f);
    EXPECT_EQ(d.error, can::DecodeError::kOk);
    if (const auto* nav = std::get_if<can::NavSolution>(&d.message)) {
      p.times.push_back(nav->time_tag.to_us());
      EXPECT_EQ(nav->time_tag.to_us(), t);
    }
    return io::Status{};
  };
  io::EstimatorLoop<Estimator<double>> loop(est, io::Geodetic{34 * deg, -118 * deg, 60}, nullptr, send, publish_hz);
  const TimeUs period = us_per_second / hz;
  const int n = static_cast<int>(std::lround(seconds_run * hz));
  for (int k = 0; k < n; ++k) {
    io::Sample s;
    can::ImuIncrement m;
    m.delta_velocity[2] = -g0 / hz;  // at rest, level
    s.message = m;
    s.time_us = 1000000 + k * period;
    loop.feed(s);
  }
  p.steps = est.estimate().steps;
  EXPECT_EQ(loop.publish_counts().published, p.times.size());
  EXPECT_EQ(loop.publish_counts().failures, 0U);
  return p;
}

TEST(EstimatorLoop, The3501RateFollowsTheImuTimeStampsAtAnyRate) {
  for (const int hz : {50, 100, 200, 400}) {
    const Published p = run_loop(hz, 10.0, 10.0);
    EXPECT_EQ(p.steps, static_cast<std::uint64_t>(10 * hz)) << hz;  // one step per increment
    // 10 s from t = 1 s at 10 Hz: one frame in each of the 100 periods [1.0, 1.1), ... [10.9, 11.0).
    ASSERT_EQ(p.times.size(), 100U) << hz;
    for (std::size_t i = 0; i < p.times.size(); ++i) EXPECT_EQ(p.times[i], 1000000 + TimeUs(i) * 100000) << hz;
  }
  EXPECT_EQ(run_loop(200, 10.0, 4.0).times.size(), 40U);   // 250 ms periods
  EXPECT_EQ(run_loop(50, 10.0, 50.0).times.size(), 500U);  // as fast as the IMU: every step
}

TEST(NavSolution, TheEstimateGoesOutAsWgs84AndComesBackThroughTheCodec) {
  Estimate<double> e;
  e.time_us = 123456789;
  e.position << 100, -50, -20;
  e.velocity << 1, 2, 3;
  e.euler = {0.1, -0.2, 3.0};
  const io::LocalFrame frame({34 * deg, -118 * deg, 60});
  can::Frame f;
  ASSERT_EQ(can::encode(io::nav_solution(e, frame), f), can::EncodeStatus::kOk);
  const can::Decoded d = can::decode_any(f);
  ASSERT_EQ(d.error, can::DecodeError::kOk);
  const auto& nav = std::get<can::NavSolution>(d.message);
  EXPECT_EQ(nav.time_tag.to_us(), 123456789);
  const io::Ned back = frame.to_ned({nav.latitude, nav.longitude, nav.altitude});
  EXPECT_NEAR(back.north, 100, 0.01);  // F@0 semicircles: 2^-31 pi rad, about 1 cm
  EXPECT_NEAR(back.east, -50, 0.01);
  EXPECT_NEAR(back.down, -20, 1e-3);
  EXPECT_NEAR(nav.velocity_north, 1, 1e-5);
  EXPECT_NEAR(nav.velocity_east, 2, 1e-5);
  EXPECT_NEAR(nav.velocity_up, -3, 1e-5);  // up = -down
  EXPECT_NEAR(nav.roll, 0.1, 1e-8);
  EXPECT_NEAR(nav.pitch, -0.2, 1e-8);
  EXPECT_NEAR(nav.heading, 3.0, 1e-8);
}


TEST(EstimateCsv, OneSchemaWithUnitsAndRowsThatParseBack) {
  std::string header = io::estimate_csv_header();
  ASSERT_EQ(header.back(), '\n');
  header.pop_back();
  const auto names = heliest::test::split_fields(header);
  ASSERT_EQ(names.size(), 35U);
  EXPECT_EQ(names[0], "time[s]");
  for (const std::string& n : names) {  // every column has a unit, but the integer codes and q1..q4
    if (n != "mode" && n.rfind("flags_", 0) != 0 && n.size() != 2) {
      EXPECT_NE(n.find('['), std::string::npos) << n;
    }
  }

  Estimate<double> e;
  e.time_us = 4000000123;
  e.mode = EstimatorMode::navigating;
  e.flags_now = flag_gps_timeout;
  e.flags_latched = flag_attitude_reset;
  e.euler = {0.1, -0.2, 3.0};
  e.position << 1.25, -2.5, 1e-7;
  e.velocity << 0.5, 0.25, -0.125;
  e.gyro_bias << 1e-4, -2e-4, 3e-4;
  e.attitude_variance << 1e-6, 4e-6, 9e-6, 1e-10, 4e-10, 9e-10;
  e.translation_variance << 0.01, 0.04, 0.09, 1e-4, 4e-4, 9e-4;
  std::string row = io::estimate_csv_row(e);
  ASSERT_EQ(row.back(), '\n');
  row.pop_back();
  const auto f = heliest::test::split_fields(row);
  ASSERT_EQ(f.size(), names.size());
  EXPECT_EQ(f[0], "4000.000123");  // printed from the integer microseconds
  EXPECT_EQ(f[1], "2");
  EXPECT_EQ(f[f.size() - 2], std::to_string(flag_gps_timeout));
  EXPECT_EQ(f.back(), std::to_string(flag_attitude_reset));
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return std::strtod(f[i].c_str(), nullptr);
    ADD_FAILURE() << name;
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(col("phi[rad]"), 0.1);
  EXPECT_DOUBLE_EQ(col("psi[rad]"), 3.0);
  EXPECT_DOUBLE_EQ(col("down[m]"), 1e-7);
  EXPECT_DOUBLE_EQ(col("vd[m/s]"), -0.125);
  EXPECT_DOUBLE_EQ(col("bias_r[rad/s]"), 3e-4);
  EXPECT_DOUBLE_EQ(col("sd_dtheta_z[rad]"), 3e-3);
  EXPECT_DOUBLE_EQ(col("sd_bias_q[rad/s]"), 2e-5);
  EXPECT_DOUBLE_EQ(col("sd_east[m]"), 0.2);
  EXPECT_DOUBLE_EQ(col("sd_vd[m/s]"), 0.03);
  EXPECT_DOUBLE_EQ(col("q4"), 1.0);
  EXPECT_EQ(io::seconds_text(-1500000), "-1.500000");
  std::string none;
  io::append_no_estimate(none);
  EXPECT_EQ(none.size(), names.size() - 1);  // an empty field after each comma
}

}  // namespace
}  // namespace heliest::test

// The sensor CSV format: exact write-read round trips of every input kind, rows with the wrong
// cells reported by line number and skipped, headers checked by column name.
#include <gtest/gtest.h>

#include <sstream>

#include "can/sensor_csv.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::io {
namespace {

std::vector<can::AnyMessage> random_inputs(int n) {
  heliest_support::Rng rng(8);
  const auto u = [&](heliest_support::Rng& g) { return g.uniform(-3, 3); };
  std::vector<can::AnyMessage> out;
  for (int i = 0; i < n; ++i) {
    const can::TimeTag tt{static_cast<std::int64_t>(rng() >> 2)};  // full positive DF@20 range
    switch (i % 4) {
      case 0: {
        can::ImuIncrement m;
        m.time_tag = tt;
        for (auto& v : m.delta_theta) v = u(rng) * 1e-3;
        for (auto& v : m.delta_velocity) v = u(rng);
        out.emplace_back(m);
        break;
      }
      case 1: { can::CompassYaw m; m.time_tag = tt; m.yaw = u(rng); out.emplace_back(m); break; }
      case 2: { can::Inclinometers m; m.time_tag = tt; m.roll = u(rng); m.pitch = u(rng) / 2; out.emplace_back(m); break; }
      case 3: { can::GpsFix m; m.time_tag = tt; m.latitude = u(rng) / 2; m.longitude = u(rng); m.altitude = 1000 * u(rng);
                m.quality = static_cast<std::uint16_t>(rng() % 6); m.satellites = static_cast<std::uint16_t>(rng() % 20);
                out.emplace_back(m); break; }
    }
  }
  return out;
}

TEST(SensorCsv, EveryKindRoundTripsExactly) {
  const auto msgs = random_inputs(400);
  std::stringstream io;
  io << "# written by the test\n" << kSensorCsvHeader << "\n";
  for (const auto& m : msgs) ASSERT_TRUE(write_sensor_csv_row(io, m));
  SensorCsvReader reader(io);
  can::AnyMessage got;
  std::size_t k = 0;
  while (reader.next(got)) {
    ASSERT_LT(k, msgs.size());
    const auto& want = msgs[k++];
    ASSERT_EQ(got.index(), want.index());
    std::visit([&](const auto& g) {
      using M = std::decay_t<decltype(g)>;
      if constexpr (!std::is_same_v<M, std::monostate>) {
        const M& w = std::get<M>(want);
        // %.17g round-trips every double; the tag in seconds is what the CSV carries.
        EXPECT_EQ(g.time_tag.seconds(), w.time_tag.seconds());
        if constexpr (std::is_same_v<M, can::ImuIncrement>) {
          for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(g.delta_theta[i], w.delta_theta[i]);
            EXPECT_EQ(g.delta_velocity[i], w.delta_velocity[i]);
          }
        } else if constexpr (std::is_same_v<M, can::CompassYaw>) {
          EXPECT_EQ(g.yaw, w.yaw);
        } else if constexpr (std::is_same_v<M, can::Inclinometers>) {
          EXPECT_EQ(g.roll, w.roll);
          EXPECT_EQ(g.pitch, w.pitch);
        } else if constexpr (std::is_same_v<M, can::GpsFix>) {
          EXPECT_EQ(g.latitude, w.latitude);
          EXPECT_EQ(g.longitude, w.longitude);
          EXPECT_EQ(g.altitude, w.altitude);
          EXPECT_EQ(g.quality, w.quality);
          EXPECT_EQ(g.satellites, w.satellites);
        }
      }
    }, got);
  }
  EXPECT_EQ(k, msgs.size());
  EXPECT_EQ(reader.malformed_lines(), 0U);
}

TEST(SensorCsv, StatusAndNavigationMessagesAreNotSensorRows) {
  std::ostringstream out;
  EXPECT_FALSE(write_sensor_csv_row(out, can::AnyMessage(can::SystemStatus{})));
  EXPECT_FALSE(write_sensor_csv_row(out, can::AnyMessage(can::NavSolution{})));
  EXPECT_TRUE(out.str().empty());
}

TEST(SensorCsv, BadRowsAreReportedWithTheirLineAndSkipped) {
  std::istringstream in(std::string(kSensorCsvHeader) + "\n" +
                        "1.0,compass,,,,,,,0.5,,,,,,,\n"           // 2 ok
                        "1.1,sonar,,,,,,,0.5,,,,,,,\n"             // 3 unknown kind
                        "1.2,compass,,,,,,,,,,,,,,\n"              // 4 yaw empty
                        "1.3,compass,,,,,,,abc,,,,,,,\n"           // 5 not a number
                        "1.4,compass,,,,,,,nan,,,,,,,\n"           // 6 NaN
                        "1.5,compass,,,,,,,0.5,0.1,,,,,,\n"        // 7 roll in a compass row
                        "1.6,gps,,,,,,,,,,0.6,-2,10,2.5,7\n"       // 8 quality not whole
                        "\n"                                       // 9 blank
                        "1.7,inclinometers,,,,,,,,0.1,0.2,,,,,\n"  // 10 ok
                        "2e7,compass,,,,,,,0.5,,,,,,,\n");         // 11 tag out of range
  SensorCsvReader reader(in);
  can::AnyMessage m;
  int ok = 0;
  while (reader.next(m)) ++ok;
  EXPECT_EQ(ok, 2);
  ASSERT_EQ(reader.malformed_lines(), 7U);
  const std::pair<std::size_t, const char*> expect[] = {
      {3, "unknown kind 'sonar'"}, {4, "yaw_rad is empty"}, {5, "not a finite number: 'abc'"},
      {6, "not a finite number: 'nan'"}, {7, "roll_rad is not used by a compass row"},
      {8, "fix_quality must be a whole number"}, {11, "beyond"}};
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(reader.errors()[i].line, expect[i].first);
    EXPECT_NE(reader.errors()[i].message.find(expect[i].second), std::string::npos) << reader.errors()[i].message;
  }
}

TEST(SensorCsv, ColumnsMayComeInAnyOrderButNoneMayBeMissing) {
  std::istringstream reordered(
      "kind,time_tag_s,yaw_rad,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,"
      "roll_rad,pitch_rad,lat_rad,lon_rad,alt_m,fix_quality,satellites\n"
      "compass,3.5,0.25,,,,,,,,,,,,,\n");
  SensorCsvReader a(reordered);
  can::AnyMessage m;
  ASSERT_TRUE(a.next(m));
  EXPECT_EQ(std::get<can::CompassYaw>(m).yaw, 0.25);
  EXPECT_EQ(std::get<can::CompassYaw>(m).time_tag.seconds(), 3.5);

  std::istringstream missing("time_tag_s,kind,yaw_rad\n1,compass,0.1\n");
  SensorCsvReader b(missing);
  EXPECT_FALSE(b.next(m));
  EXPECT_FALSE(b.header_ok());
  ASSERT_EQ(b.errors().size(), 1U);
  EXPECT_EQ(b.errors()[0].line, 1U);
  EXPECT_NE(b.errors()[0].message.find("dtheta_x_rad"), std::string::npos);

  std::istringstream empty("# nothing but a comment\n");
  SensorCsvReader c(empty);
  EXPECT_FALSE(c.next(m));
  EXPECT_NE(c.errors().at(0).message.find("no header"), std::string::npos);
  EXPECT_EQ(c.malformed_lines(), 0U);  // a missing header is the file's fault, not a line's

  // Found by fuzzing: empty input counted one malformed line out of none.
  std::istringstream nothing("");
  SensorCsvReader d(nothing);
  EXPECT_FALSE(d.next(m));
  EXPECT_EQ(d.lines(), 0U);
  EXPECT_EQ(d.malformed_lines(), 0U);
  ASSERT_EQ(d.errors().size(), 1U);
  EXPECT_NE(d.errors()[0].message.find("empty input"), std::string::npos);
}

}  // namespace
}  // namespace heliest::io

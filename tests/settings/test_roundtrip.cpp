// Settings files: print -> read back -> the same structs (defaults and every preset), each key
// reaching exactly its own member, every member having a key, configs/cmigits.toml equal to the
// default-constructed structs, and docs/settings.md holding the generated key reference.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "fields.hpp"
#include "heliest/common/constants.hpp"
#include "settings/settings.hpp"

namespace {

using namespace settings_test;
namespace hs = heliest::settings;

const std::string kSource = HELIEST_SOURCE_DIR;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string errors_of(const hs::ReadResult& r) {
  std::string s;
  for (const hs::Error& e : r.errors) s += hs::to_string(e) + "\n";
  return s;
}

// The test's own TOML literal of a double (printf's 17 significant digits read back exactly).
std::string literal(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17e", x);
  return buf;
}

TEST(SettingsRoundTrip, DefaultsPrintedReadBackIdentical) {
  const hs::Settings defaults;
  const std::string text = hs::write_toml(defaults);
  const hs::ReadResult r = hs::read_text(text, "printed");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  std::string which;
  EXPECT_TRUE(all_same(r.settings, defaults, &which)) << which;
}

TEST(SettingsRoundTrip, PrintedFileSetsEveryKey) {
  // Every key of the test's own list appears as "name = " in its table of the printed file.
  const std::string text = hs::write_toml(hs::Settings());
  for (const Field& f : fields()) {
    const std::size_t table = text.find(std::string("\n[") + f.table + "]\n");
    ASSERT_NE(table, std::string::npos) << f.table;
    const std::size_t next = text.find("\n[", table + 1);
    const std::size_t key = text.find(std::string("\n") + f.name + " = ", table);
    EXPECT_TRUE(key != std::string::npos && key < next) << f.table << " " << f.name;
  }
}

TEST(SettingsRoundTrip, CmigitsPresetIsTheDefaults) {
  const hs::ReadResult r = hs::read_file(kSource + "/configs/cmigits.toml");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  std::string which;
  EXPECT_TRUE(all_same(r.settings, hs::Settings(), &which)) << which;
  // Not vacuous: the preset sets every key itself (read over a base where every field differs, it
  // still gives the defaults).
  hs::Settings other;
  other.estimator.attitude.sigma_r *= 2;
  const hs::ReadResult over = hs::read_file(kSource + "/configs/cmigits.toml", other);
  ASSERT_TRUE(over.ok()) << errors_of(over);
  EXPECT_TRUE(all_same(over.settings, hs::Settings(), &which)) << which;
  // The paper's figures, derived by hand: 0.009 and 0.0005012 (deg/s)/sqrt(Hz), 100 deg/s range.
  EXPECT_DOUBLE_EQ(r.settings.estimator.attitude.sigma_r, 0.009 * heliest::pi / 180);
  EXPECT_DOUBLE_EQ(r.settings.estimator.attitude.sigma_w, 0.0005012 * heliest::pi / 180);
  EXPECT_DOUBLE_EQ(r.settings.estimator.gyro_range_per_axis, 100 * heliest::pi / 180);
  EXPECT_DOUBLE_EQ(r.settings.estimator.translation.sigma_gps, 0.07);
}

TEST(SettingsRoundTrip, MemsPresetFigures) {
  const hs::ReadResult r = hs::read_file(kSource + "/configs/mems.toml");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  const auto& e = r.settings.estimator;
  // ICM-20602 data sheet figures, converted by hand: 0.004 (deg/s)/sqrt(Hz), 2000 deg/s, 16 g.
  EXPECT_NEAR(e.attitude.sigma_r, 0.004 * heliest::pi / 180, 1e-15);
  EXPECT_NEAR(e.gyro_range_per_axis, 2000 * heliest::pi / 180, 1e-12);
  EXPECT_NEAR(e.accelerometer_range_per_axis, 16 * 9.80665, 1e-12);
  // The norm limits admit a sample saturated on all three axes.
  EXPECT_GE(e.attitude.max_rate_norm, std::sqrt(3.0) * e.gyro_range_per_axis);
  EXPECT_GE(e.translation.max_specific_force, std::sqrt(3.0) * e.accelerometer_range_per_axis);
  EXPECT_EQ(e.gps_period_us, 200000);
  EXPECT_DOUBLE_EQ(e.translation.gps_period, 0.2);
}

TEST(SettingsRoundTrip, PresetsPrintedReadBackIdentical) {
  for (const char* preset : {"cmigits.toml", "mems.toml"}) {
    const hs::ReadResult first = hs::read_file(kSource + "/configs/" + preset);
    ASSERT_TRUE(first.ok()) << preset << "\n" << errors_of(first);
    const hs::ReadResult again = hs::read_text(hs::write_toml(first.settings), "printed");
    ASSERT_TRUE(again.ok()) << preset << "\n" << errors_of(again);
    std::string which;
    EXPECT_TRUE(all_same(again.settings, first.settings, &which)) << preset << ": " << which;
  }
}

// A valid value different from the default, and its TOML literal written by the test.
std::string changed_literal(const Field& f, const hs::Settings& d) {
  void* p = f.member(const_cast<hs::Settings&>(d));
  if (std::string(f.name) == "magnetic_date") return "2026.5";  // a decimal year: 0 or 1900 .. 2100
  switch (f.kind) {
    case Kind::real: {
      const double v = *static_cast<double*>(p);
      return literal(v == 0 ? 0.125 : v * 1.5);
    }
    case Kind::time_us: return std::to_string(*static_cast<std::int64_t*>(p) + 1000);
    case Kind::u16: return std::to_string(*static_cast<std::uint16_t*>(p) + 1);
    case Kind::u32: return std::to_string(*static_cast<std::uint32_t*>(p) + 1);
    case Kind::boolean: return *static_cast<bool*>(p) ? "false" : "true";
    case Kind::vec3: return "[0.125, -0.25, 0.5]";
    case Kind::string: return "\"wmm2025\"";  // the one model besides the default "none"
    case Kind::filter: return "\"coupled\"";  // the one mode besides the default
    case Kind::mat3:
      return std::string(f.name) == "rotation" ? "[[0, -1, 0], [1, 0, 0], [0, 0, 1]]"  // 90 deg about z
                                               : "[[1.25, 0.125, 0], [0.125, 0.75, 0], [0, 0, 1]]";
  }
  return "";
}

// Writes the changed value into expected, as the test reads its own literal.
void apply_changed(const Field& f, hs::Settings& expected) {
  void* p = f.member(expected);
  if (std::string(f.name) == "magnetic_date") {
    *static_cast<double*>(p) = 2026.5;
    return;
  }
  switch (f.kind) {
    case Kind::real: {
      double& v = *static_cast<double*>(p);
      v = std::stod(literal(v == 0 ? 0.125 : v * 1.5));
      break;
    }
    case Kind::time_us: *static_cast<std::int64_t*>(p) += 1000; break;
    case Kind::u16: *static_cast<std::uint16_t*>(p) += 1; break;
    case Kind::u32: *static_cast<std::uint32_t*>(p) += 1; break;
    case Kind::boolean: *static_cast<bool*>(p) = !*static_cast<bool*>(p); break;
    case Kind::vec3: *static_cast<Eigen::Vector3d*>(p) = Eigen::Vector3d(0.125, -0.25, 0.5); break;
    case Kind::string: *static_cast<std::string*>(p) = "wmm2025"; break;
    case Kind::filter: *static_cast<heliest::FilterMode*>(p) = heliest::FilterMode::coupled; break;
    case Kind::mat3: {
      Eigen::Matrix3d m;
      if (std::string(f.name) == "rotation") m << 0, -1, 0, 1, 0, 0, 0, 0, 1;
      else m << 1.25, 0.125, 0, 0.125, 0.75, 0, 0, 0, 1;
      *static_cast<Eigen::Matrix3d*>(p) = m;
      break;
    }
  }
}

TEST(SettingsRoundTrip, EachKeyReachesExactlyItsMember) {
  const hs::Settings d;
  for (const Field& f : fields()) {
    std::string text = std::string("[") + f.table + "]\n" + f.name + " = " + changed_literal(f, d) + "\n";
    hs::Settings expected = d;
    apply_changed(f, expected);
    // The two GPS intervals must agree: changed together, each in its own unit.
    const std::string name = f.name;
    if (name == "gps_period") {
      text += "[estimator]\ngps_period_us = 1500000\n";
      expected.estimator.gps_period_us = 1500000;
    } else if (name == "gps_period_us") {
      text += "[translation]\ngps_period = 1.001\n";
      expected.estimator.translation.gps_period = 1.001;
    }
    const hs::ReadResult r = hs::read_text(text, "one-key");
    ASSERT_TRUE(r.ok()) << text << errors_of(r);
    std::string which;
    EXPECT_TRUE(all_same(r.settings, expected, &which)) << text << "differs at " << which;
    EXPECT_FALSE(same(f, r.settings, d)) << text << "left the default";
  }
}

TEST(SettingsRoundTrip, EveryStructMemberHasAKey) {
  // Member counts of the library's structs against the keys of the test's own list (which the
  // previous tests tie to the code's table): a member added without a key fails here.
  auto count = [](const char* table) {
    std::size_t n = 0;
    for (const Field& f : fields()) n += std::string(f.table) == table;
    return n;
  };
  EXPECT_EQ(member_count<heliest::AttitudeFilterConfig<double>>(), count("attitude"));
  EXPECT_EQ(member_count<heliest::TranslationFilterConfig<double>>(), count("translation"));
  EXPECT_EQ(member_count<heliest::SensorHealthConfig>(), count("health.gps"));
  // EstimatorConfig: the two filter configs, three SensorHealthConfig and the RestDetectorConfig,
  // then its own keys; the [estimator] table also holds MagneticModelSettings' two (the model and
  // its date) and the rest detector's four (rest_*).
  EXPECT_EQ(member_count<heliest::settings::MagneticModelSettings>(), 2U);
  EXPECT_EQ(member_count<heliest::RestDetectorConfig<double>>(), 4U);
  // The [coupled] table: CoupledSettings, whose NavFrame (its four members) is one member.
  EXPECT_EQ(member_count<heliest::ins::NavFrame<double>>(), 4U);
  EXPECT_EQ(member_count<heliest::CoupledSettings<double>>(), count("coupled") - 4 + 1);
  EXPECT_EQ(member_count<heliest::EstimatorConfig<double>>(), 2 + 3 + 1 + 1 + count("estimator") - 2 - 4);
  EXPECT_EQ(member_count<heliest::io::SensorFrames>(), count("imu") + count("magnetometer"));
  // And the printed file holds no key the test's list lacks.
  std::istringstream lines(hs::write_toml(hs::Settings()));
  std::size_t assignments = 0;
  for (std::string line; std::getline(lines, line);) assignments += line.find(" = ") != std::string::npos && line[0] != '#';
  EXPECT_EQ(assignments, fields().size());
}

TEST(SettingsDoc, HoldsTheGeneratedReference) {
  const std::string doc = slurp(kSource + "/docs/settings.md");
  const std::string begin = "<!-- begin generated: heliest-settings-doc -->\n";
  const std::string end = "<!-- end generated -->";
  const std::size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_TRUE(a != std::string::npos && b != std::string::npos && a < b) << "markers missing in docs/settings.md";
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), hs::reference_markdown())
      << "docs/settings.md is out of date: put the output of heliest-settings-doc between its markers";
  for (const Field& f : fields()) EXPECT_NE(doc.find(std::string("| `") + f.name + "` |"), std::string::npos) << f.name;
}

}  // namespace

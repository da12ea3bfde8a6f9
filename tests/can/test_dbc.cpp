// docs/heliest.dbc against the codec: the DBC is parsed here, its signals are decoded from the same
// frames the codec decodes, and every physical value must agree. A standard tool reading captures
// with the DBC therefore sees what heliest sees.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "heliest/can/codec.hpp"
#include "wire_oracle.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::can {
namespace {

struct Signal {
  std::string name;
  int start = 0, length = 0;
  bool little_endian = true, is_signed = false;
  double factor = 1, offset = 0;
  std::string unit;
};
struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 0;
  bool fd = false;
  std::vector<Signal> signals;
};

std::map<std::uint32_t, DbcMessage> parse_dbc(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+\w+)");
  const std::regex sg(
      R"(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[[^\]]*\]\s*\"([^\"]*)\")");
  const std::regex fmt(R"(^BA_\s+\"VFrameFormat\"\s+BO_\s+(\d+)\s+(\d+)\s*;)");
  std::map<std::uint32_t, DbcMessage> out;
  DbcMessage* cur = nullptr;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, bo)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      cur = &out[id];
      cur->id = id;
      cur->name = m[2];
      cur->dlc = std::stoi(m[3]);
    } else if (cur && std::regex_search(line, m, sg)) {
      Signal s;
      s.name = m[1];
      s.start = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.little_endian = m[4] == "1";
      s.is_signed = m[5] == "-";
      s.factor = std::stod(m[6]);
      s.offset = std::stod(m[7]);
      s.unit = m[8];
      cur->signals.push_back(s);
    } else if (std::regex_search(line, m, fmt)) {
      out[static_cast<std::uint32_t>(std::stoul(m[1]))].fd = std::stoi(m[2]) == 14;
    } else if (line.empty()) {
      cur = nullptr;
    }
  }
  return out;
}

// Raw value of an Intel (little-endian) signal, as DBC tools extract it.
double physical(const Signal& s, const Frame& f) {
  std::uint64_t raw = 0;
  for (int i = 0; i < s.length; ++i) {
    const int bit = s.start + i;
    if (f.data[bit / 8] & (1U << (bit % 8))) raw |= std::uint64_t{1} << i;
  }
  double v = static_cast<double>(raw);
  if (s.is_signed && s.length < 64 && (raw >> (s.length - 1)) & 1U)
    v = static_cast<double>(static_cast<std::int64_t>(raw) - (std::int64_t{1} << s.length));
  return v * s.factor + s.offset;
}

using Getter = std::function<double(const AnyMessage&)>;
template <class M>
Getter get(double (*fn)(const M&)) {
  return [fn](const AnyMessage& a) { return fn(std::get<M>(a)); };
}

// Codec fields by DBC signal name; header and checksum signals are checked against the raw words.
const std::map<std::string, std::map<std::string, Getter>>& codec_fields() {
  static const std::map<std::string, std::map<std::string, Getter>> f = {
      {"ImuIncrement",
       {{"DeltaThetaX", get<ImuIncrement>([](const ImuIncrement& m) { return m.delta_theta[0]; })},
        {"DeltaThetaY", get<ImuIncrement>([](const ImuIncrement& m) { return m.delta_theta[1]; })},
        {"DeltaThetaZ", get<ImuIncrement>([](const ImuIncrement& m) { return m.delta_theta[2]; })},
        {"DeltaVelocityX", get<ImuIncrement>([](const ImuIncrement& m) { return m.delta_velocity[0]; })},
        {"DeltaVelocityY", get<ImuIncrement>([](const ImuIncrement& m) { return m.delta_velocity[1]; })},
        {"DeltaVelocityZ", get<ImuIncrement>([](const ImuIncrement& m) { return m.delta_velocity[2]; })}}},
      {"SystemStatus",
       {{"Mode", get<SystemStatus>([](const SystemStatus& m) { return double(m.mode); })},
        {"SvsTracked", get<SystemStatus>([](const SystemStatus& m) { return double(m.svs_tracked); })},
        {"PositionMeasurements", get<SystemStatus>([](const SystemStatus& m) { return double(m.position_measurements); })},
        {"VelocityMeasurements", get<SystemStatus>([](const SystemStatus& m) { return double(m.velocity_measurements); })},
        {"FigureOfMerit", get<SystemStatus>([](const SystemStatus& m) { return double(m.figure_of_merit); })},
        {"HorizontalError", get<SystemStatus>([](const SystemStatus& m) { return m.horizontal_error; })},
        {"VerticalError", get<SystemStatus>([](const SystemStatus& m) { return m.vertical_error; })},
        {"VelocityError", get<SystemStatus>([](const SystemStatus& m) { return m.velocity_error; })},
        {"GpsMeasurementAvailable", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity & 1); })},
        {"InsMeasurementAvailable", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 1 & 1); })},
        {"GpsDataLate", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 2 & 1); })},
        {"GpsTimeValid", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 3 & 1); })},
        {"TimemarkTimeout", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 4 & 1); })},
        {"BitFailure", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 5 & 1); })},
        {"ConstellationChange", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 6 & 1); })},
        {"ImuSaturated", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 7 & 1); })},
        {"InclinometerHealth", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 8 & 3); })},
        {"CompassHealth", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 10 & 3); })},
        {"GpsHealth", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 12 & 3); })},
        {"CovarianceRepaired", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 14 & 1); })},
        {"Reinitialised", get<SystemStatus>([](const SystemStatus& m) { return double(m.validity >> 15 & 1); })}}},
      {"NavSolution",
       {{"Latitude", get<NavSolution>([](const NavSolution& m) { return m.latitude; })},
        {"Longitude", get<NavSolution>([](const NavSolution& m) { return m.longitude; })},
        {"Altitude", get<NavSolution>([](const NavSolution& m) { return m.altitude; })},
        {"VelocityNorth", get<NavSolution>([](const NavSolution& m) { return m.velocity_north; })},
        {"VelocityEast", get<NavSolution>([](const NavSolution& m) { return m.velocity_east; })},
        {"VelocityUp", get<NavSolution>([](const NavSolution& m) { return m.velocity_up; })},
        {"Pitch", get<NavSolution>([](const NavSolution& m) { return m.pitch; })},
        {"Roll", get<NavSolution>([](const NavSolution& m) { return m.roll; })},
        {"Heading", get<NavSolution>([](const NavSolution& m) { return m.heading; })}}},
      {"CompassYaw", {{"Yaw", get<CompassYaw>([](const CompassYaw& m) { return m.yaw; })}}},
      {"Inclinometers",
       {{"Roll", get<Inclinometers>([](const Inclinometers& m) { return m.roll; })},
        {"Pitch", get<Inclinometers>([](const Inclinometers& m) { return m.pitch; })}}},
      {"GpsFix",
       {{"Latitude", get<GpsFix>([](const GpsFix& m) { return m.latitude; })},
        {"Longitude", get<GpsFix>([](const GpsFix& m) { return m.longitude; })},
        {"Altitude", get<GpsFix>([](const GpsFix& m) { return m.altitude; })},
        {"FixQuality", get<GpsFix>([](const GpsFix& m) { return double(m.quality); })},
        {"Satellites", get<GpsFix>([](const GpsFix& m) { return double(m.satellites); })}}},
      {"ImuRate",
       {{"RateX", get<ImuRate>([](const ImuRate& m) { return m.rate[0]; })},
        {"RateY", get<ImuRate>([](const ImuRate& m) { return m.rate[1]; })},
        {"RateZ", get<ImuRate>([](const ImuRate& m) { return m.rate[2]; })},
        {"SpecificForceX", get<ImuRate>([](const ImuRate& m) { return m.specific_force[0]; })},
        {"SpecificForceY", get<ImuRate>([](const ImuRate& m) { return m.specific_force[1]; })},
        {"SpecificForceZ", get<ImuRate>([](const ImuRate& m) { return m.specific_force[2]; })}}},
      {"AccelerometerVector",
       {{"SpecificForceX", get<AccelerometerVector>([](const AccelerometerVector& m) { return m.specific_force[0]; })},
        {"SpecificForceY", get<AccelerometerVector>([](const AccelerometerVector& m) { return m.specific_force[1]; })},
        {"SpecificForceZ", get<AccelerometerVector>([](const AccelerometerVector& m) { return m.specific_force[2]; })}}},
      {"MagnetometerVector",
       {{"FieldX", get<MagnetometerVector>([](const MagnetometerVector& m) { return m.field[0]; })},
        {"FieldY", get<MagnetometerVector>([](const MagnetometerVector& m) { return m.field[1]; })},
        {"FieldZ", get<MagnetometerVector>([](const MagnetometerVector& m) { return m.field[2]; })}}},
      {"GpsAccuracy",
       {{"HorizontalAccuracy", get<GpsAccuracy>([](const GpsAccuracy& m) { return m.horizontal; })},
        {"VerticalAccuracy", get<GpsAccuracy>([](const GpsAccuracy& m) { return m.vertical; })}}},
      {"GpsVelocity",
       {{"VelocityNorth", get<GpsVelocity>([](const GpsVelocity& m) { return m.velocity_north; })},
        {"VelocityEast", get<GpsVelocity>([](const GpsVelocity& m) { return m.velocity_east; })},
        {"VelocityDown", get<GpsVelocity>([](const GpsVelocity& m) { return m.velocity_down; })},
        {"VelocityAccuracy", get<GpsVelocity>([](const GpsVelocity& m) { return m.accuracy; })}}},
  };
  return f;
}

double time_tag_of(const AnyMessage& a) {
  return std::visit([](const auto& m) -> double {
    if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) return NAN;
    else return m.time_tag.seconds();
  }, a);
}

const std::string kDbc = std::string(HELIEST_SOURCE_DIR) + "/docs/heliest.dbc";

TEST(CanDbc, ListsExactlyTheCodecsMessagesAsCanFdFrames) {
  const auto dbc = parse_dbc(kDbc);
  ASSERT_EQ(dbc.size(), test::all_messages().size());
  for (const auto& facts : test::all_messages()) {
    ASSERT_TRUE(dbc.count(facts.can_id)) << "no BO_ for 0x" << std::hex << facts.can_id;
    const DbcMessage& m = dbc.at(facts.can_id);
    EXPECT_EQ(m.dlc, facts.frame_len) << m.name;
    EXPECT_TRUE(m.fd) << m.name << " is not marked VFrameFormat StandardCAN_FD";
    EXPECT_TRUE(codec_fields().count(m.name)) << "DBC message " << m.name << " unknown to this test";
  }
}

TEST(CanDbc, SignalsDecodeTheSameValuesAsTheCodec) {
  const auto dbc = parse_dbc(kDbc);
  heliest_support::Rng rng(1999);
  int compared = 0;
  for (const auto& facts : test::all_messages()) {
    const DbcMessage& dm = dbc.at(facts.can_id);
    const auto& fields = codec_fields().at(dm.name);
    // Every codec field must have its DBC signal.
    for (const auto& [name, _] : fields) {
      bool found = false;
      for (const auto& s : dm.signals) found = found || s.name == name;
      EXPECT_TRUE(found) << dm.name << "." << name << " missing from the DBC";
    }
    for (int trial = 0; trial < 500; ++trial) {
      const auto flags = static_cast<std::uint16_t>(rng());
      const auto data = test::random_words(rng, facts.data_words);
      const Frame f = test::build_frame(facts.can_id, facts.message_id, flags, data, facts.frame_len);
      const Decoded d = decode_any(f);
      ASSERT_TRUE(d.error == DecodeError::kOk || d.error == DecodeError::kInvalidData);
      double tt_high = 0, tt_low = 0;
      for (const Signal& s : dm.signals) {
        ASSERT_TRUE(s.little_endian) << s.name;
        const double v = physical(s, f);
        const auto words = test::words_of(f.data, 6 + facts.data_words);
        if (s.name == "Sync") EXPECT_EQ(v, 0x81FF);
        else if (s.name == "MessageId") EXPECT_EQ(v, d.header.message_id);
        else if (s.name == "WordCount") EXPECT_EQ(v, d.header.word_count);
        else if (s.name == "HeaderChecksum") EXPECT_EQ(v, words[4]);
        else if (s.name == "DataChecksum") EXPECT_EQ(v, words.back());
        else if (s.name.rfind("Flag", 0) == 0) {
          // Flag bits: the signal's bits of the flags word as the codec reports it.
          const int first = s.start - 48;
          EXPECT_EQ(v, (d.header.flags >> first) & ((1U << s.length) - 1)) << s.name;
        } else if (s.name == "TimeTagHigh") tt_high = v;
        else if (s.name == "TimeTagLow") tt_low = v;
        else {
          ASSERT_TRUE(fields.count(s.name)) << dm.name << "." << s.name << " not known to the codec";
          const double c = fields.at(s.name)(d.message);
          // Same raw count times the same factor; the DBC prints the factor with 17 digits.
          EXPECT_NEAR(v, c, 1e-15 * std::max(1.0, std::abs(c))) << dm.name << "." << s.name;
          ++compared;
        }
      }
      // Tools see the time tag as two signals whose sum is the DF@20 value.
      const double tt = time_tag_of(d.message);
      EXPECT_NEAR(tt_high + tt_low, tt, 1e-9) << dm.name;
    }
  }
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace heliest::can

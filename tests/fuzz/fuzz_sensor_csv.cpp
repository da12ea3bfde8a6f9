// Fuzz target: the sensor CSV reader (src/can/sensor_csv.hpp), versions 1 and 2, on arbitrary text.
// Oracles: rows and malformed lines never outnumber the lines read; every malformed line has a
// line number and a reason; every row read writes back (write_sensor_csv_row, or for version 2
// write_sensor_csv_v2_row with a gps row's accuracy and velocity) into a file of the same version
// that reads back as the same records (kinds, time) and nothing malformed.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "can/sensor_csv.hpp"
#include "fuzz_check.hpp"

namespace io = heliest::io;
namespace can = heliest::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  io::SensorCsvReader reader(in, 4);
  io::SensorRecord r;
  std::vector<io::SensorRecord> row;  // version 2: a gps row's records, accuracy and velocity first
  while (reader.next(r)) {
    row.push_back(r);
    const bool extra = std::holds_alternative<can::GpsAccuracy>(r.message) ||
                       std::holds_alternative<can::GpsVelocity>(r.message);
    HELIEST_FUZZ_CHECK(!extra || reader.version() == 2, "line %zu: a gps extra in version 1", reader.lines());
    if (extra) continue;  // its fix follows
    for (const auto& x : row)
      HELIEST_FUZZ_CHECK(x.line == r.line && x.time_us == r.time_us, "line %zu: a row's records differ in line or time",
                         reader.lines());
    std::ostringstream out;
    if (reader.version() == 1) {
      out << io::kSensorCsvHeader << '\n';
      HELIEST_FUZZ_CHECK(io::write_sensor_csv_row(out, r.message), "line %zu: a row read cannot be written", reader.lines());
    } else {
      const can::GpsAccuracy* acc = nullptr;
      const can::GpsVelocity* vel = nullptr;
      for (const auto& x : row) {
        if (const auto* a = std::get_if<can::GpsAccuracy>(&x.message)) acc = a;
        if (const auto* v = std::get_if<can::GpsVelocity>(&x.message)) vel = v;
      }
      out << io::kSensorCsvV2Magic << '\n' << io::kSensorCsvV2Header << '\n';
      HELIEST_FUZZ_CHECK(io::write_sensor_csv_v2_row(out, r, acc, vel), "line %zu: a version 2 row read cannot be written",
                         reader.lines());
    }
    std::istringstream again(out.str());
    io::SensorCsvReader back(again);
    for (const auto& want : row) {
      io::SensorRecord got;
      HELIEST_FUZZ_CHECK(back.next(got), "line %zu: its own row '%s' does not read back: %s", reader.lines(),
                         out.str().c_str(), back.errors().empty() ? "" : back.errors().front().message.c_str());
      HELIEST_FUZZ_CHECK(got.message.index() == want.message.index(), "line %zu: kind changed on the way back",
                         reader.lines());
      HELIEST_FUZZ_CHECK(got.time_us == want.time_us && got.dt_s == want.dt_s, "line %zu: time or dt changed on the way back",
                         reader.lines());
    }
    io::SensorRecord more;
    HELIEST_FUZZ_CHECK(!back.next(more) && back.malformed_lines() == 0, "line %zu: one row became more", reader.lines());
    row.clear();
  }
  HELIEST_FUZZ_CHECK(row.empty(), "a gps row's accuracy or velocity without its fix");
  HELIEST_FUZZ_CHECK(reader.rows() + reader.malformed_lines() <= reader.lines(), "%llu rows + %llu malformed > %zu lines",
                     static_cast<unsigned long long>(reader.rows()),
                     static_cast<unsigned long long>(reader.malformed_lines()), reader.lines());
  for (const io::LineError& e : reader.errors())
    HELIEST_FUZZ_CHECK(e.line <= reader.lines() && !e.message.empty(), "error without a place or reason");
  return 0;
}

// Fuzz target: the sensor CSV reader (src/can/sensor_csv.hpp) on arbitrary text.
// Oracles: rows and malformed lines never outnumber the lines read; every malformed line has a
// line number and a reason; every row read writes back (write_sensor_csv_row) into a file that
// reads back as one row of the same kind and nothing malformed.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "can/sensor_csv.hpp"
#include "fuzz_check.hpp"

namespace io = heliest::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  io::SensorCsvReader reader(in, 4);
  heliest::can::AnyMessage m;
  while (reader.next(m)) {
    std::ostringstream out;
    out << io::kSensorCsvHeader << '\n';
    HELIEST_FUZZ_CHECK(io::write_sensor_csv_row(out, m), "line %zu: a row read cannot be written", reader.lines());
    std::istringstream again(out.str());
    io::SensorCsvReader back(again);
    heliest::can::AnyMessage m2;
    HELIEST_FUZZ_CHECK(back.next(m2), "line %zu: its own row '%s' does not read back: %s", reader.lines(),
                       out.str().c_str(), back.errors().empty() ? "" : back.errors().front().message.c_str());
    HELIEST_FUZZ_CHECK(m2.index() == m.index(), "line %zu: kind changed on the way back", reader.lines());
    HELIEST_FUZZ_CHECK(!back.next(m2) && back.malformed_lines() == 0, "line %zu: one row became more", reader.lines());
  }
  HELIEST_FUZZ_CHECK(reader.rows() + reader.malformed_lines() <= reader.lines(), "%llu rows + %llu malformed > %zu lines",
                     static_cast<unsigned long long>(reader.rows()),
                     static_cast<unsigned long long>(reader.malformed_lines()), reader.lines());
  for (const io::LineError& e : reader.errors())
    HELIEST_FUZZ_CHECK(e.line <= reader.lines() && !e.message.empty(), "error without a place or reason");
  return 0;
}

// Fuzz target: the candump log reader (src/can/candump_log.hpp) on arbitrary text.
// Oracles: every line ends as exactly one of record, blank or malformed (the counts add up); a
// malformed line always carries a message naming its line; every record formats back (with 9
// fractional digits, so nothing is rounded) into a line that parses to the same record.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "can/candump_log.hpp"
#include "fuzz_check.hpp"

namespace io = heliest::io;

namespace {

bool same(const io::LogRecord& a, const io::LogRecord& b) {
  return a.seconds == b.seconds && a.nanoseconds == b.nanoseconds && a.interface == b.interface &&
         a.frame.id == b.frame.id && a.frame.len == b.frame.len && a.frame.fd == b.frame.fd &&
         a.frame.fd_flags == b.frame.fd_flags && std::memcmp(a.frame.data, b.frame.data, a.frame.len) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  io::CandumpReader reader(in, 4);
  io::LogRecord r;
  std::uint64_t records = 0;
  while (reader.next(r)) {
    ++records;
    const std::string line = io::format_candump_line(r, 9);
    io::LogRecord back;
    std::string why;
    const io::LineKind k = io::parse_candump_line(line, back, &why);
    HELIEST_FUZZ_CHECK(k == io::LineKind::kRecord, "line %zu: its own formatting '%s' does not parse: %s",
                       reader.lines(), line.c_str(), why.c_str());
    HELIEST_FUZZ_CHECK(same(r, back), "line %zu: '%s' does not round-trip", reader.lines(), line.c_str());
  }
  HELIEST_FUZZ_CHECK(records == reader.records(), "records %llu vs %llu", static_cast<unsigned long long>(records),
                     static_cast<unsigned long long>(reader.records()));
  HELIEST_FUZZ_CHECK(reader.records() + reader.blank_lines() + reader.malformed_lines() == reader.lines(),
                     "%zu lines, but %llu records + %llu blank + %llu malformed", reader.lines(),
                     static_cast<unsigned long long>(reader.records()),
                     static_cast<unsigned long long>(reader.blank_lines()),
                     static_cast<unsigned long long>(reader.malformed_lines()));
  for (const io::LineError& e : reader.errors())
    HELIEST_FUZZ_CHECK(e.line >= 1 && e.line <= reader.lines() && !e.message.empty(), "error without a place or reason");
  return 0;
}

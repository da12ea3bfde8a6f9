#pragma once
// candump log files (`candump -L`, read by `canplayer`): one frame a line,
//   (1436509052.249713) vcan0 123#DEADBEEF        classic frame
//   (1436509052.249713) vcan0 123##1DEADBEEF      CAN FD frame; the digit after ## is the FD flags
// Timestamps carry 6 or 9 fractional digits. A malformed line is reported with its line number,
// counted and skipped: reading goes on.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "heliest/can/frame.hpp"
#include "heliest/common/time.hpp"

namespace heliest::io {

// The timestamp is kept as the file writes it (whole seconds and nanoseconds, so that a 9-digit
// log round-trips exactly); programs take it as heliest::TimeUs through time_us().
struct LogRecord {
  std::int64_t seconds = 0;      // timestamp, whole seconds
  std::uint32_t nanoseconds = 0;  // and its fraction
  std::string interface;
  can::Frame frame;

  TimeUs time_us() const { return seconds * us_per_second + nanoseconds / 1000; }
};

enum class LineKind { kRecord, kBlank, kMalformed };

// Parses one line (without its newline). On kMalformed, *why says what is wrong.
LineKind parse_candump_line(std::string_view line, LogRecord& out, std::string* why = nullptr);

// The line for a record, as candump -L writes it. digits: 6 or 9 fractional digits.
std::string format_candump_line(const LogRecord& r, int digits = 6);

struct LineError {
  std::size_t line = 0;
  std::string message;
};

class CandumpReader {
 public:
  // Keeps the first keep_errors messages; every malformed line is counted regardless.
  explicit CandumpReader(std::istream& in, std::size_t keep_errors = 100);

  // The next frame; false at the end of the input. Blank and malformed lines are skipped.
  bool next(LogRecord& out);

  std::size_t lines() const { return line_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t blank_lines() const { return blank_; }
  std::uint64_t malformed_lines() const { return malformed_; }
  const std::vector<LineError>& errors() const { return errors_; }

 private:
  std::istream& in_;
  std::size_t keep_;
  std::size_t line_ = 0;
  std::uint64_t records_ = 0, blank_ = 0, malformed_ = 0;
  std::vector<LineError> errors_;
  std::string buf_, why_;
};

class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out, int digits = 6) : out_(out), digits_(digits) {}
  void write(const LogRecord& r);
  void write(std::int64_t ns_since_epoch, const std::string& interface, const can::Frame& f);

 private:
  std::ostream& out_;
  int digits_;
};

}  // namespace heliest::io

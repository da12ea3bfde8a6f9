#pragma once
// One interface over heliest's three inputs: a candump capture, a live SocketCAN interface and the
// sensor CSV. Each yields decoded messages in arrival order with their time tags checked
// (TimeTagMonitor), and keeps the counts a program reports at exit: frames read, decoded, rejected
// by reason, lines skipped, samples dropped, kernel drops, error frames.
#include <array>
#include <cstdint>
#include <optional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "can/socketcan.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/can/time_tags.hpp"
#include "heliest/common/time.hpp"

namespace heliest::io {

struct Sample {
  can::AnyMessage message;
  TimeUs time_us = 0;     // the message's time tag, unwrapped across GPS week rollovers
  TimeUs receive_us = 0;  // kernel receive time (live), log timestamp (capture), 0 (CSV)
  double dt_s = 0;        // an increment's own interval (sensor CSV version 2 imu rows); 0: from the time tags
};

struct SourceStats {
  const char* unit = "frames";      // what frames_read counts: "frames" or (CSV) "rows"
  std::uint64_t frames_read = 0;    // frames or CSV rows taken from the input
  std::uint64_t foreign_frames = 0;  // frames outside heliest's identifiers, skipped
  ErrorFrameCounts error_frames;     // error frames (live, or logged by candump -e)
  can::ErrorCounts decode;          // decode outcome per kind
  can::TimeTagStats time;           // time-tag checks of the decoded messages
  std::uint64_t lines = 0, malformed_lines = 0;
  std::vector<LineError> line_errors;  // the first of them, with line numbers
  bool live = false;
  SocketStats socket;  // live input only
};

enum class SourceStatus {
  kSample,  // a sample in `out`
  kEnd,     // end of the file
  kIdle,    // live input: nothing within the timeout (the interface may be down: see stats)
  kFailed,  // unusable input: error() says why
};

class MessageSource {
 public:
  virtual ~MessageSource() = default;
  virtual SourceStatus next(Sample& out) = 0;
  virtual const SourceStats& stats() = 0;
  const std::string& error() const { return error_; }
  // The NED origin the input names (a sensor CSV version 2 "# origin" line: degrees, degrees, m).
  virtual std::optional<std::array<double, 3>> origin_deg() { return std::nullopt; }

 protected:
  std::string error_;
};

// Each returns nullptr and sets *why when the input cannot be used at all.
std::unique_ptr<MessageSource> open_capture(const std::string& path, std::string* why);
// A capture read from a stream the caller keeps (heliest-soak's in-memory bus): kEnd means "nothing
// more for now"; after the caller appends lines and clears the stream's state, next() goes on.
std::unique_ptr<MessageSource> open_capture_stream(std::istream& in);
std::unique_ptr<MessageSource> open_interface(const std::string& interface, int idle_timeout_ms,
                                              std::string* why, const SocketOptions& options = {});
// A sensor CSV, version 1 or 2 (can/sensor_csv.hpp). Version 1's time tags are checked like a
// capture's (TimeTagMonitor); version 2's time_us is taken as it is (any epoch), its order per kind
// checked by the reader, which reports a row out of order with its line and skips it.
std::unique_ptr<MessageSource> open_sensor_csv(const std::string& path, std::string* why);

// The exit summary: one line per group of counts, then the skipped lines with their numbers.
void print_summary(std::ostream& out, const std::string& input, const SourceStats& s);

}  // namespace heliest::io

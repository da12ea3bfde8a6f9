#include "can/message_source.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <ostream>

#include "can/sensor_csv.hpp"

namespace heliest::io {
namespace {

bool is_heliest_id(std::uint32_t id) {
  return !(id & (can::kEffFlag | can::kRtrFlag | can::kErrFlag)) &&
         (id & can::kHeliestCanIdMask) == can::kHeliestCanIdBase;
}

// Decode and time-check one frame: true when it yields a sample.
bool accept_frame(const can::Frame& f, SourceStats& st, can::TimeTagMonitor& mon, Sample& out) {
  ++st.frames_read;
  if (f.id & can::kErrFlag) {
    st.error_frames.add(f.id);
    return false;
  }
  if (!is_heliest_id(f.id)) {
    ++st.foreign_frames;
    return false;
  }
  can::Decoded d = can::decode_counted(f, st.decode);
  if (d.error != can::DecodeError::kOk) return false;
  const can::TimeCheck c = mon.check(d.message, &out.time_us);
  st.time = mon.stats();
  if (c == can::TimeCheck::kBackwards || c == can::TimeCheck::kRepeated) return false;
  out.message = d.message;
  return true;
}

// A stream read by Reader (CandumpReader or SensorCsvReader): both count lines and keep line errors.
// The stream is a file the source owns, or (open_capture_stream) one the caller keeps filling.
template <class Reader>
class FileSource : public MessageSource {
 public:
  explicit FileSource(std::ifstream in) : file_(std::move(in)), in_(file_), reader_(in_) {}
  explicit FileSource(std::istream& in) : in_(in), reader_(in_) {}
  const SourceStats& stats() override {
    stats_.lines = reader_.lines();
    stats_.malformed_lines = reader_.malformed_lines();
    stats_.line_errors = reader_.errors();
    return stats_;
  }

 protected:
  std::ifstream file_;
  std::istream& in_;
  Reader reader_;
  can::TimeTagMonitor mon_;
  SourceStats stats_;
};

class CaptureSource : public FileSource<CandumpReader> {
 public:
  using FileSource::FileSource;
  SourceStatus next(Sample& out) override {
    LogRecord r;
    while (reader_.next(r)) {
      if (accept_frame(r.frame, stats_, mon_, out)) {
        out.receive_us = r.time_us();
        return SourceStatus::kSample;
      }
    }
    if (in_.bad()) {
      error_ = std::string("read error: ") + std::strerror(errno);
      return SourceStatus::kFailed;
    }
    return SourceStatus::kEnd;
  }
};

class InterfaceSource : public MessageSource {
 public:
  InterfaceSource(CanSocket s, int idle_ms) : socket_(std::move(s)), idle_ms_(idle_ms) { stats_.live = true; }
  SourceStatus next(Sample& out) override {
    for (;;) {
      Received r;
      switch (socket_.receive(r, idle_ms_)) {
        case ReadStatus::kFrame:
          if (accept_frame(r.frame, stats_, mon_, out)) {
            out.receive_us = r.kernel_time_ns / 1000;
            return SourceStatus::kSample;
          }
          break;
        case ReadStatus::kErrorFrame: ++stats_.frames_read; break;  // counted by the socket
        case ReadStatus::kTimeout:
        case ReadStatus::kInterfaceDown: return SourceStatus::kIdle;
        case ReadStatus::kFailed: error_ = socket_.last_error(); return SourceStatus::kFailed;
      }
    }
  }
  const SourceStats& stats() override {
    stats_.socket = socket_.stats();
    stats_.error_frames = stats_.socket.errors;
    return stats_;
  }

 private:
  CanSocket socket_;
  int idle_ms_;
  can::TimeTagMonitor mon_;
  SourceStats stats_;
};

class CsvSource : public FileSource<SensorCsvReader> {
 public:
  explicit CsvSource(std::ifstream in) : FileSource(std::move(in)) { stats_.unit = "rows"; }
  SourceStatus next(Sample& out) override {
    SensorRecord r;
    while (reader_.next(r)) {
      if (reader_.version() == 1) {
        ++stats_.frames_read;
        const can::TimeCheck c = mon_.check(r.message, &out.time_us);
        stats_.time = mon_.stats();
        if (c == can::TimeCheck::kBackwards || c == can::TimeCheck::kRepeated) continue;
      } else {
        // Rows, not records: a gps row gives its accuracy and velocity records before its fix.
        if (!std::holds_alternative<can::GpsAccuracy>(r.message) && !std::holds_alternative<can::GpsVelocity>(r.message))
          ++stats_.frames_read;
        ++stats_.time.accepted;
        out.time_us = r.time_us;
      }
      out.message = r.message;
      out.dt_s = r.dt_s;
      out.receive_us = 0;
      return SourceStatus::kSample;
    }
    if (!reader_.header_ok()) {
      const LineError* e = reader_.errors().empty() ? nullptr : &reader_.errors()[0];
      error_ = !e ? "no header" : e->line == 0 ? e->message : "line " + std::to_string(e->line) + ": " + e->message;
      return SourceStatus::kFailed;
    }
    return SourceStatus::kEnd;
  }
  std::optional<std::array<double, 3>> origin_deg() override {
    reader_.read_header();
    return reader_.origin_deg();
  }
};

std::ifstream open_file(const std::string& path, const char* what, std::string* why) {
  std::ifstream in(path);
  if (!in && why) *why = std::string("cannot open ") + what + " '" + path + "': " + std::strerror(errno);
  return in;
}

}  // namespace

std::unique_ptr<MessageSource> open_capture(const std::string& path, std::string* why) {
  std::ifstream in = open_file(path, "capture", why);
  if (!in) return nullptr;
  return std::make_unique<CaptureSource>(std::move(in));
}

std::unique_ptr<MessageSource> open_capture_stream(std::istream& in) { return std::make_unique<CaptureSource>(in); }

std::unique_ptr<MessageSource> open_interface(const std::string& interface, int idle_timeout_ms,
                                              std::string* why, const SocketOptions& options) {
  CanSocket s;
  const Status st = s.open(interface, options);
  if (!st.ok) {
    if (why) *why = st.message;
    return nullptr;
  }
  return std::make_unique<InterfaceSource>(std::move(s), idle_timeout_ms);
}

std::unique_ptr<MessageSource> open_sensor_csv(const std::string& path, std::string* why) {
  std::ifstream in = open_file(path, "sensor CSV", why);
  if (!in) return nullptr;
  return std::make_unique<CsvSource>(std::move(in));
}

void print_summary(std::ostream& out, const std::string& input, const SourceStats& s) {
  out << input << ": " << s.unit << " read " << s.frames_read;
  if (s.foreign_frames) out << " (" << s.foreign_frames << " not heliest's, skipped)";
  if (s.error_frames.frames) {
    out << ", error frames " << s.error_frames.frames;
    for (std::size_t k = 0; k < kErrorClasses; ++k)
      if (s.error_frames.by_class[k])
        out << " " << to_string(static_cast<ErrorClass>(k)) << " " << s.error_frames.by_class[k];
  }
  if (std::string(s.unit) == "frames") {
    out << ", decoded " << s.decode.decoded() << ", rejected " << s.decode.rejected();
    for (std::size_t k = 1; k < can::kDecodeErrorKinds; ++k)
      if (s.decode.by_kind[k]) out << ", " << can::short_name(static_cast<can::DecodeError>(k)) << " " << s.decode.by_kind[k];
  }
  out << "\n" << input << ": time tags accepted " << s.time.accepted << ", backwards " << s.time.backwards
      << ", repeated " << s.time.repeated << ", gaps " << s.time.gaps << " (samples dropped "
      << s.time.missing_increments << "), week rollovers " << s.time.week_rollovers << "\n";
  if (s.live) {
    out << input << ": kernel drops " << s.socket.kernel_drops << ", interface down "
        << s.socket.down_events << ", resumed " << s.socket.resumed << "\n";
  } else {
    out << input << ": lines " << s.lines << ", malformed " << s.malformed_lines << "\n";
    for (const auto& e : s.line_errors) out << input << ":" << e.line << ": skipped: " << e.message << "\n";
    if (s.malformed_lines > s.line_errors.size())
      out << input << ": (" << s.malformed_lines - s.line_errors.size() << " more malformed lines not listed)\n";
  }
}

}  // namespace heliest::io

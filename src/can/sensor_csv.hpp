#pragma once
// The sensor CSV format: heliest's inputs from systems that do not speak CAN. One row per sample,
// its time and kind first; the columns a kind does not use stay empty. Units are in the header.
// Two versions are read (docs/can-frames.md, "Inputs without CAN", describes both):
//
// Version 2 (first line exactly "# heliest-sensor-csv 2"; sensor_csv_v2.cpp): int64 microsecond
// time_us of any epoch, imu increments with their own dt_s, imu_rate, raw accelerometer and
// magnetometer vectors, GPS fixes in degrees with their accuracies and velocity, compass and
// inclinometers; an optional "# origin LAT_DEG LON_DEG ALT_M" comment; rows time-ordered per kind.
//
// Version 1 (no version line; the header names time_tag_s):
//   time_tag_s,kind,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,yaw_rad,
//   roll_rad,pitch_rad,lat_rad,lon_rad,alt_m,fix_quality,satellites
//
//   kind           columns used
//   imu            dtheta_x..z_rad (increments over the interval, body axes), dv_x..z_mps
//   compass        yaw_rad (true heading)
//   inclinometers  roll_rad, pitch_rad
//   gps            lat_rad, lon_rad, alt_m (WGS-84), fix_quality (0 none, 1, 2 DGPS, 4, 5), satellites
//
// Lines starting with '#' and blank lines are skipped; the header may list the columns in any order.
// A malformed row is counted, reported (line and column) and skipped; nothing throws.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/time.hpp"

namespace heliest::io {

extern const char* const kSensorCsvHeader;    // version 1's header row
extern const char* const kSensorCsvV2Magic;   // "# heliest-sensor-csv 2"
extern const char* const kSensorCsvV2Header;  // version 2's header row, the columns in the importer's order

// One sample of the file. A version 2 gps row gives up to three records, in this order and with the
// same time: GpsAccuracy (when an accuracy is given), GpsVelocity (when a velocity is given), GpsFix;
// on CAN 4005 and 4006 also come before their 4002.
struct SensorRecord {
  TimeUs time_us = 0;  // version 2: time_us; version 1: time_tag_s to the nearest microsecond
  double dt_s = 0;     // version 2 imu rows: the increment's interval; otherwise 0 (from the time stamps)
  can::AnyMessage message;  // its time_tag: time_us when below 2^20 s, else time_us modulo 2^20 s
  std::size_t line = 0;     // the line it came from
};

// Version 1: one row for m (ImuIncrement, CompassYaw, Inclinometers or GpsFix); false for other kinds.
bool write_sensor_csv_row(std::ostream& out, const can::AnyMessage& m);

// Version 2: one row for r. A GpsFix row takes its accuracy and velocity from acc and vel (nullptr:
// empty cells); an ImuIncrement needs r.dt_s > 0. False (nothing written) for messages that have no
// row of their own (GpsAccuracy, GpsVelocity, 3500, 3501) and for values that cannot be written (not
// finite, dt_s not positive).
bool write_sensor_csv_v2_row(std::ostream& out, const SensorRecord& r, const can::GpsAccuracy* acc = nullptr,
                             const can::GpsVelocity* vel = nullptr);

class SensorCsvReader {
 public:
  explicit SensorCsvReader(std::istream& in, std::size_t keep_errors = 100);

  // Reads the version line, comments and header (next() does it if not yet done); false when the
  // input is unusable (errors() says why). Idempotent.
  bool read_header();

  // The next sample (false at the end). A malformed row is counted, reported and skipped.
  bool next(SensorRecord& out);
  bool next(can::AnyMessage& out);

  bool header_ok() const { return header_ok_; }
  int version() const { return version_; }  // 1 or 2 once the header is read, else 0
  // The "# origin" line of a version 2 file (degrees, degrees, metres), if it has one before the header.
  const std::optional<std::array<double, 3>>& origin_deg() const { return origin_deg_; }
  std::size_t lines() const { return line_; }
  std::uint64_t rows() const { return rows_; }
  std::uint64_t malformed_lines() const { return malformed_; }
  const std::vector<LineError>& errors() const { return errors_; }

 private:
  bool header_v1(const std::vector<std::string>& cells);
  bool header_v2(const std::vector<std::string>& cells);
  bool parse_row_v1(const std::string& line, can::AnyMessage& out, std::string& why) const;
  bool parse_row_v2(const std::vector<std::string>& cells, std::string& why);
  void comment_v2(const std::string& line);
  void error(const std::string& why);

  std::istream& in_;
  std::size_t keep_;
  std::size_t line_ = 0;
  std::uint64_t rows_ = 0, malformed_ = 0;
  bool header_read_ = false, header_ok_ = false;
  int version_ = 0;
  std::vector<int> column_of_;  // our column index -> position in the file's rows, -1 if absent
  std::size_t header_cells_ = 0;
  std::optional<std::array<double, 3>> origin_deg_;
  std::vector<LineError> errors_;
  // Version 2: records of the row read last not yet handed out, and the last time per kind.
  SensorRecord pending_[3];
  int pending_n_ = 0, pending_next_ = 0;
  std::vector<TimeUs> last_time_;
  std::vector<bool> seen_kind_;
};

// The version 2 row parser's pieces, shared with the reader (sensor_csv_v2.cpp).
namespace sensor_csv_detail {
std::vector<std::string> split(const std::string& line);
bool blank_or_comment(const std::string& line);
}  // namespace sensor_csv_detail

}  // namespace heliest::io

#pragma once
// The sensor CSV format: heliest's inputs from systems that do not speak CAN. One row per sample,
// its time tag and kind first; the columns a kind does not use stay empty. Units are in the header.
//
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
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "heliest/can/codec.hpp"

namespace heliest::io {

extern const char* const kSensorCsvHeader;

// Writes one row for m (ImuIncrement, CompassYaw, Inclinometers or GpsFix); false for other kinds.
bool write_sensor_csv_row(std::ostream& out, const can::AnyMessage& m);

class SensorCsvReader {
 public:
  explicit SensorCsvReader(std::istream& in, std::size_t keep_errors = 100);

  // The next sample (false at the end). A malformed row is counted, reported and skipped.
  bool next(can::AnyMessage& out);

  bool header_ok() const { return header_ok_; }
  std::size_t lines() const { return line_; }
  std::uint64_t rows() const { return rows_; }
  std::uint64_t malformed_lines() const { return malformed_; }
  const std::vector<LineError>& errors() const { return errors_; }

 private:
  bool read_header();
  bool parse_row(const std::string& line, can::AnyMessage& out, std::string& why) const;
  void error(const std::string& why);

  std::istream& in_;
  std::size_t keep_;
  std::size_t line_ = 0;
  std::uint64_t rows_ = 0, malformed_ = 0;
  bool header_read_ = false, header_ok_ = false;
  std::vector<int> column_of_;  // our column index -> position in the file's rows, -1 if absent
  std::vector<LineError> errors_;
};

}  // namespace heliest::io

#pragma once
// Decoded messages -> sensor CSV version 2, as a stream (heliest-can decode --format sensor-csv2):
// the rows a capture's messages make, with what version 2 needs that a message does not carry.
//   - An increment's dt_s is the interval from the previous increment's time tag, or one nominal
//     interval (the shortest seen) after a gap of more than 1.5 of them: what heliest-run takes from
//     the tags (src/io/estimator_input.hpp), so both paths integrate alike. The first increment is
//     held until the second gives the interval (rows stay time-ordered per kind, as the format asks).
//   - 4005 and 4006 go into the row of the 4002 with their time tag (one without it is dropped and
//     counted).
#include <cstdint>
#include <iosfwd>

#include "can/sensor_csv.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/time.hpp"

namespace heliest::io {

class SensorCsvV2Stream {
 public:
  // Writes the version line and the header.
  explicit SensorCsvV2Stream(std::ostream& out);

  // One message at time t (its unwrapped time tag). False when it makes no row (3500, 3501, a lone
  // accuracy or velocity, a value that cannot be written): counted in skipped().
  bool add(const can::AnyMessage& m, TimeUs t);
  // At the end: a first increment never followed by a second has no interval: skipped.
  void finish();

  std::uint64_t rows() const { return rows_; }
  std::uint64_t skipped() const { return skipped_; }

 private:
  bool write(const SensorRecord& r, const can::GpsAccuracy* acc = nullptr, const can::GpsVelocity* vel = nullptr);

  std::ostream& out_;
  std::uint64_t rows_ = 0, skipped_ = 0;
  int increments_ = 0;
  TimeUs last_imu_us_ = 0, period_us_ = 0;
  SensorRecord held_;  // the first increment, until the second
  can::GpsAccuracy acc_;
  can::GpsVelocity vel_;
  TimeUs acc_us_ = 0, vel_us_ = 0;
  bool has_acc_ = false, has_vel_ = false;
};

}  // namespace heliest::io

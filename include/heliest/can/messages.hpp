#pragma once
// The messages heliest exchanges over CAN, as typed structs in SI units (radians, metres, m/s).
// 3500-3502 are the C-MIGITS's own (User's Guide ch. 6); 4000-4007 are heliest's, in the same
// framing and number formats, for the sensors the C-MIGITS does not carry (paper sec. 2: compass,
// two inclinometers, differential GPS; issue 12: the raw vectors of a MEMS IMU and magnetometer,
// GPS accuracy and velocity). docs/can-frames.md and docs/heliest.dbc describe the bytes.
#include <cstdint>

#include "heliest/can/fixed_point.hpp"

namespace heliest::can {

// Header flags word (word 4).
inline constexpr std::uint16_t kFlagDisconnect = 1U << 5;
inline constexpr std::uint16_t kFlagConnect = 1U << 6;
inline constexpr std::uint16_t kFlagInvalidData = 1U << 7;
inline constexpr std::uint16_t kFlagCommandReject = 1U << 8;
inline constexpr std::uint16_t kFlagHandshake = 1U << 9;
inline constexpr std::uint16_t kFlagNak = 1U << 10;
inline constexpr std::uint16_t kFlagAck = 1U << 11;
inline constexpr std::uint16_t kFlagAckRequest = 1U << 12;
inline constexpr std::uint16_t kFlagReady = 1U << 15;  // always set on output

// 3502: sensor increments summed over the output interval, body axes (x nose, y right wing,
// z down), not compensated for sensor errors or gravity. These are the gyro and accelerometer
// inputs of the attitude and translational filters.
struct ImuIncrement {
  TimeTag time_tag;
  double delta_theta[3] = {};     // rad, F@0 radians: range [-1, 1) rad per interval
  double delta_velocity[3] = {};  // m/s, F@10: range [-1024, 1024) m/s per interval
};

// 3500 mode word values.
enum class NavMode : std::uint16_t {
  kTest = 1, kInitialization = 2, kFineAlign = 4, kAirAlign = 5, kTransferAlign = 6,
  kAirNavigation = 7, kLandNavigation = 8, kGpsOnly = 9,
};

// 3500 validity word bits.
inline constexpr std::uint16_t kValidGpsMeasurement = 1U << 0;
inline constexpr std::uint16_t kValidInsMeasurement = 1U << 1;
inline constexpr std::uint16_t kValidGpsDataLate = 1U << 2;
inline constexpr std::uint16_t kValidGpsTime = 1U << 3;
inline constexpr std::uint16_t kValidTimemarkTimeout = 1U << 4;
inline constexpr std::uint16_t kValidBitFailure = 1U << 5;
inline constexpr std::uint16_t kValidConstellationChange = 1U << 6;
// Bits 7-15 are spare in the C-MIGITS's 3500; heliest's own 3500 (its estimator's status,
// src/io/system_status.hpp) carries its health there, so a C-MIGITS parser still reads the message.
inline constexpr std::uint16_t kValidImuSaturated = 1U << 7;         // an IMU sample beyond range, since start
inline constexpr int kValidInclinometerHealthShift = 8;              // bits 8-9: a SensorHealthCode
inline constexpr int kValidCompassHealthShift = 10;                  // bits 10-11
inline constexpr int kValidGpsHealthShift = 12;                      // bits 12-13
inline constexpr std::uint16_t kValidCovarianceRepaired = 1U << 14;  // a covariance repaired, since start
inline constexpr std::uint16_t kValidReinitialised = 1U << 15;       // re-aligned or attitude re-opened, since start

// Two-bit health of an aiding sensor in heliest's 3500 validity word.
enum class SensorHealthCode : std::uint16_t { kOk = 0, kTimedOut = 1, kFailed = 2, kStuck = 3 };

constexpr SensorHealthCode sensor_health(std::uint16_t validity, int shift) {
  return static_cast<SensorHealthCode>((validity >> shift) & 3U);
}
constexpr std::uint16_t with_sensor_health(std::uint16_t validity, int shift, SensorHealthCode h) {
  return static_cast<std::uint16_t>((validity & ~(3U << shift)) | (static_cast<unsigned>(h) << shift));
}

// 3500, 1 Hz.
struct SystemStatus {
  TimeTag time_tag;
  std::uint16_t mode = 0;  // a NavMode value; kept raw so that unlisted values survive
  std::uint16_t validity = 0;
  std::uint16_t svs_tracked = 0;
  std::uint16_t position_measurements = 0;
  std::uint16_t velocity_measurements = 0;
  std::uint16_t figure_of_merit = 0;
  double horizontal_error = 0;  // m, F@15, expected horizontal position error
  double vertical_error = 0;    // m, F@15
  double velocity_error = 0;    // m/s, F@10
};

// 3501: the navigation solution. heliest publishes its own estimate in this form.
struct NavSolution {
  TimeTag time_tag;
  double latitude = 0;   // rad, F@0 semicircles, saturated at +-pi
  double longitude = 0;  // rad, F@0 semicircles, wrapped into [-pi, pi)
  double altitude = 0;   // m above the WGS-84 ellipsoid, F@15
  double velocity_north = 0, velocity_east = 0, velocity_up = 0;  // m/s, F@10
  double pitch = 0;    // rad, F@0 semicircles, nose up positive, saturated
  double roll = 0;     // rad, right wing down positive, wrapped
  double heading = 0;  // rad, true, clockwise from north, wrapped
};

// 4000: magnetic compass, converted to true heading (the paper's yaw measurement).
struct CompassYaw {
  TimeTag time_tag;
  double yaw = 0;  // rad, F@0 semicircles, wrapped into [-pi, pi)
};

// 4001: the two inclinometers (the paper's roll and pitch measurements).
struct Inclinometers {
  TimeTag time_tag;
  double roll = 0;   // rad, F@0 semicircles, wrapped
  double pitch = 0;  // rad, F@0 semicircles, saturated
};

// 4002 fix quality values (as in NMEA GGA).
enum class FixQuality : std::uint16_t {
  kNone = 0, kStandalone = 1, kDifferential = 2, kRtkFixed = 4, kRtkFloat = 5,
};

// 4002: a raw GPS position fix, the translational filter's measurement.
struct GpsFix {
  TimeTag time_tag;
  double latitude = 0;   // rad, F@0 semicircles, saturated
  double longitude = 0;  // rad, F@0 semicircles, wrapped
  double altitude = 0;   // m above the WGS-84 ellipsoid, F@15
  std::uint16_t quality = 0;     // a FixQuality value
  std::uint16_t satellites = 0;  // satellites used
};

// 4003: accelerometer vector, specific force in the sensor's axes (rotated to the body by the
// settings' sensor frames at the boundary). F@8 m/s^2: range +-256 m/s^2 (a 16 g sensor reaches
// 157), LSB 2^-23 m/s^2 = 1.2e-7 m/s^2, far below a MEMS accelerometer's noise.
struct AccelerometerVector {
  TimeTag time_tag;
  double specific_force[3] = {};  // m/s^2, F@8
};

// 4004: magnetometer vector, the raw field in the sensor's axes (hard and soft iron not removed).
// F@4 gauss: range +-16 gauss (the largest range of common MEMS magnetometers; the Earth's field is
// 0.25-0.65 gauss), LSB 2^-27 gauss = 7.5e-9 gauss.
struct MagnetometerVector {
  TimeTag time_tag;
  double field[3] = {};  // gauss, F@4
};

// 4005: the receiver's own 1-sigma accuracy of the 4002 fix with the same time tag, sent before
// that fix. F@15 m: LSB 1.5e-5 m. 0 means "not reported" (the configured sigma is used); a negative
// accuracy is invalid and rejected at the boundary.
struct GpsAccuracy {
  TimeTag time_tag;
  double horizontal = 0;  // m, per horizontal axis, F@15
  double vertical = 0;    // m, F@15
};

// 4006: the receiver's NED velocity of the 4002 fix with the same time tag, sent before that fix,
// with its 1-sigma accuracy per axis (must be > 0: a velocity without accuracy is not used).
// F@10 m/s: range +-1024 m/s, LSB 4.8e-7 m/s.
struct GpsVelocity {
  TimeTag time_tag;
  double velocity_north = 0, velocity_east = 0, velocity_down = 0;  // m/s, F@10
  double accuracy = 0;                                              // m/s, F@10
};

// 4007: IMU rates, for IMUs that give rate and specific force at an instant rather than increments
// (the interval is taken from consecutive time tags), in the IMU's axes like 4003. F@6 rad/s:
// range +-64 rad/s (a 2000 deg/s gyro reaches 34.9 rad/s), LSB 2^-25 rad/s = 3.0e-8 rad/s; the
// specific force F@8 as in 4003.
struct ImuRate {
  TimeTag time_tag;
  double rate[3] = {};            // rad/s, F@6
  double specific_force[3] = {};  // m/s^2, F@8
};

}  // namespace heliest::can

// The simulator's sensor samples as C-MIGITS-style CAN frames in a candump capture (issue 5):
// time tags are the samples' times of validity, capture timestamps their arrival times (so GPS
// latency shows as a fix that arrives after later increments); GPS NED positions become WGS-84
// latitude, longitude and altitude about an origin.
//
// With CaptureOptions::raw (heliest-sim --capture-raw; issue 12) the capture carries what a MEMS IMU
// and magnetometer give instead of the paper's angles: each inclinometer sample becomes a 4003
// accelerometer vector and each compass sample a 4004 magnetometer vector, and each fix is preceded
// by its 4005 accuracy (the simulated receiver's sigma). The vectors are those whose angles the
// samples measured, so the library's conversion back to angles (tilt from the accelerometer,
// tilt-compensated heading) returns them:
//   accelerometer: the specific force at rest, R_bn (0, 0, -g), from the sample's roll and pitch;
//   magnetometer: R_bn B_ned, B_ned = F (cos I, 0, sin I) a constant field of strength F and dip I
//   (defaults: 0.47 gauss, 59 deg, about the field at the default origin, Los Angeles; declination
//   0: magnetic north is true north), from the compass yaw and the latest inclinometer angles.
// The default capture (raw off) is unchanged.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "can/capture.hpp"
#include "can/local_frame.hpp"
#include "heliest_sim/sensors.hpp"

namespace heliest_sim {

struct CaptureOptions {
  bool raw = false;             ///< accelerometer, magnetometer and GPS accuracy instead of the angles
  double gps_sigma = 0;         ///< m, the 4005 accuracies (horizontal and vertical): the receiver's sigma
  double field_gauss = 0.47;    ///< F, the simulated magnetic field's strength
  double dip_rad = 59 * 0.017453292519943295;  ///< I, its inclination below the horizontal
};

class CaptureRecorder {
 public:
  /// origin_deg: latitude, longitude (deg), altitude (m above the WGS-84 ellipsoid).
  CaptureRecorder(std::ostream& out, const std::string& interface, const double origin_deg[3],
                  const CaptureOptions& options = {});
  void add(const SensorSample& sample);
  std::size_t frames() const { return writer_.frames(); }
  std::size_t saturated() const { return writer_.saturated(); }
  std::size_t refused() const { return writer_.refused(); }

 private:
  heliest::io::CaptureWriter writer_;
  heliest::io::LocalFrame frame_;
  CaptureOptions options_;
  double roll_ = 0, pitch_ = 0;  // the latest inclinometer sample's, for the magnetometer
};

}  // namespace heliest_sim

// The simulator's sensor samples as C-MIGITS-style CAN frames in a candump capture (issue 5):
// time tags are the samples' times of validity, capture timestamps their arrival times (so GPS
// latency shows as a fix that arrives after later increments); GPS NED positions become WGS-84
// latitude, longitude and altitude about an origin.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "can/capture.hpp"
#include "can/local_frame.hpp"
#include "heliest_sim/sensors.hpp"

namespace heliest_sim {

class CaptureRecorder {
 public:
  /// origin_deg: latitude, longitude (deg), altitude (m above the WGS-84 ellipsoid).
  CaptureRecorder(std::ostream& out, const std::string& interface, const double origin_deg[3]);
  void add(const SensorSample& sample);
  std::size_t frames() const { return writer_.frames(); }
  std::size_t saturated() const { return writer_.saturated(); }
  std::size_t refused() const { return writer_.refused(); }

 private:
  heliest::io::CaptureWriter writer_;
  heliest::io::LocalFrame frame_;
};

}  // namespace heliest_sim

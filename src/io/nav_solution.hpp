#pragma once
// Estimate -> 3501: heliest's estimate as a C-MIGITS navigation solution (WGS-84 latitude,
// longitude and altitude about the local frame the GPS fixes were placed in, NED velocity with up
// positive, roll, pitch and heading), tagged with the estimate's time.
#include "can/local_frame.hpp"
#include "heliest/can/messages.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/estimate.hpp"

namespace heliest::io {

template <typename Scalar>
can::NavSolution nav_solution(const Estimate<Scalar>& e, const LocalFrame& frame) {
  const Geodetic g = frame.to_geodetic({double(e.position[0]), double(e.position[1]), double(e.position[2])});
  can::NavSolution nav;
  nav.time_tag = can::TimeTag::from_us(static_cast<TimeUs>(e.time_us));
  nav.latitude = g.latitude;
  nav.longitude = g.longitude;
  nav.altitude = g.altitude;
  nav.velocity_north = double(e.velocity[0]);
  nav.velocity_east = double(e.velocity[1]);
  nav.velocity_up = -double(e.velocity[2]);
  nav.roll = double(e.euler.phi);
  nav.pitch = double(e.euler.theta);
  nav.heading = double(e.euler.psi);
  return nav;
}

}  // namespace heliest::io

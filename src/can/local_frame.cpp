#include "can/local_frame.hpp"

#include <GeographicLib/Geocentric.hpp>

#include "heliest/common/constants.hpp"

namespace heliest::io {

LocalFrame::LocalFrame(const Geodetic& origin)
    : origin_(origin),
      enu_(origin.latitude / deg, origin.longitude / deg, origin.altitude, GeographicLib::Geocentric::WGS84()) {}

Ned LocalFrame::to_ned(const Geodetic& g) const {
  double e = 0, n = 0, u = 0;
  enu_.Forward(g.latitude / deg, g.longitude / deg, g.altitude, e, n, u);
  return {n, e, -u};
}

Geodetic LocalFrame::to_geodetic(const Ned& ned) const {
  Geodetic g;
  enu_.Reverse(ned.east, ned.north, -ned.down, g.latitude, g.longitude, g.altitude);
  g.latitude *= deg;
  g.longitude *= deg;
  return g;
}

}  // namespace heliest::io

#pragma once
// GPS fixes (4002, 3501) carry WGS-84 latitude, longitude and altitude; the translational filter and
// the simulator work in a local north-east-down frame about a reference point. LocalFrame converts
// between the two with GeographicLib (exact ellipsoidal geodesy through Earth-centred Earth-fixed
// coordinates; no flat-Earth shortcut). Angles in radians here; GeographicLib works in degrees.

#include <GeographicLib/LocalCartesian.hpp>

namespace heliest::io {

struct Geodetic {
  double latitude = 0;   // rad
  double longitude = 0;  // rad
  double altitude = 0;   // m above the WGS-84 ellipsoid
};

struct Ned {
  double north = 0, east = 0, down = 0;  // m
};

class LocalFrame {
 public:
  explicit LocalFrame(const Geodetic& origin);
  const Geodetic& origin() const { return origin_; }
  Ned to_ned(const Geodetic& g) const;
  Geodetic to_geodetic(const Ned& n) const;

 private:
  Geodetic origin_;
  GeographicLib::LocalCartesian enu_;  // east-north-up about the origin
};

}  // namespace heliest::io

#include "heliest_sim/capture.hpp"

#include <type_traits>
#include <variant>

#include "heliest/common/constants.hpp"
#include "heliest/common/time.hpp"

namespace heliest_sim {

namespace {
namespace can = heliest::can;
namespace io = heliest::io;
using heliest::deg;
// A sample's time as a time tag: the nearest microsecond (heliest::TimeUs), which the tag holds
// exactly enough that TimeTag::to_us gives it back.
can::TimeTag tag(double t) { return can::TimeTag::from_us(heliest::from_seconds(t)); }
}  // namespace

CaptureRecorder::CaptureRecorder(std::ostream& out, const std::string& interface, const double origin_deg[3])
    : writer_(out, interface),
      frame_(io::Geodetic{origin_deg[0] * deg, origin_deg[1] * deg, origin_deg[2]}) {}

void CaptureRecorder::add(const SensorSample& sample) {
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, ImuSample>) {
          can::ImuIncrement m;
          m.time_tag = tag(s.t_valid);
          for (int i = 0; i < 3; ++i) {
            m.delta_theta[i] = s.delta_theta[i];
            m.delta_velocity[i] = s.delta_velocity[i];
          }
          writer_.add(s.t_arrival, m);
        } else if constexpr (std::is_same_v<S, InclinometerSample>) {
          can::Inclinometers m;
          m.time_tag = tag(s.t_valid);
          m.roll = s.roll;
          m.pitch = s.pitch;
          writer_.add(s.t_arrival, m);
        } else if constexpr (std::is_same_v<S, CompassSample>) {
          can::CompassYaw m;
          m.time_tag = tag(s.t_valid);
          m.yaw = s.yaw;
          writer_.add(s.t_arrival, m);
        } else {
          const io::Geodetic g = frame_.to_geodetic({s.position[0], s.position[1], s.position[2]});
          can::GpsFix m;
          m.time_tag = tag(s.t_valid);
          m.latitude = g.latitude;
          m.longitude = g.longitude;
          m.altitude = g.altitude;
          m.quality = static_cast<std::uint16_t>(can::FixQuality::kDifferential);  // the paper's DGPS
          m.satellites = 8;
          writer_.add(s.t_arrival, m);
        }
      },
      sample);
}

}  // namespace heliest_sim

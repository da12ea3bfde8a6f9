#include "heliest_sim/capture.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

#include <Eigen/Geometry>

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

// R_bn: NED to body for the Euler angles (z-y-x: yaw, then pitch, then roll).
Eigen::Matrix3d ned_to_body(double roll, double pitch, double yaw) {
  const Eigen::Matrix3d r_nb = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  return r_nb.transpose();
}
}  // namespace

CaptureRecorder::CaptureRecorder(std::ostream& out, const std::string& interface, const double origin_deg[3],
                                 const CaptureOptions& options)
    : writer_(out, interface),
      frame_(io::Geodetic{origin_deg[0] * deg, origin_deg[1] * deg, origin_deg[2]}),
      options_(options) {}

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
          roll_ = s.roll;
          pitch_ = s.pitch;
          if (options_.raw) {
            can::AccelerometerVector a;
            a.time_tag = tag(s.t_valid);
            const Eigen::Vector3d f = ned_to_body(s.roll, s.pitch, 0) * Eigen::Vector3d(0, 0, -heliest::g0);
            for (int i = 0; i < 3; ++i) a.specific_force[i] = f[i];
            writer_.add(s.t_arrival, a);
            return;
          }
          can::Inclinometers m;
          m.time_tag = tag(s.t_valid);
          m.roll = s.roll;
          m.pitch = s.pitch;
          writer_.add(s.t_arrival, m);
        } else if constexpr (std::is_same_v<S, CompassSample>) {
          if (options_.raw) {
            can::MagnetometerVector mv;
            mv.time_tag = tag(s.t_valid);
            const Eigen::Vector3d b_ned = options_.field_gauss *
                                          Eigen::Vector3d(std::cos(options_.dip_rad), 0, std::sin(options_.dip_rad));
            const Eigen::Vector3d b = ned_to_body(roll_, pitch_, s.yaw) * b_ned;
            for (int i = 0; i < 3; ++i) mv.field[i] = b[i];
            writer_.add(s.t_arrival, mv);
            return;
          }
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
          if (options_.raw) {  // the fix's accuracy, before it with its time tag
            can::GpsAccuracy acc;
            acc.time_tag = m.time_tag;
            acc.horizontal = acc.vertical = options_.gps_sigma;
            writer_.add(s.t_arrival, acc);
          }
          if (s.velocity_sigma > 0) {  // the fix's velocity (4006), before it with its time tag
            can::GpsVelocity v;
            v.time_tag = m.time_tag;
            v.velocity_north = s.velocity[0];
            v.velocity_east = s.velocity[1];
            v.velocity_down = s.velocity[2];
            v.accuracy = s.velocity_sigma;
            writer_.add(s.t_arrival, v);
          }
          writer_.add(s.t_arrival, m);
        }
      },
      sample);
}

}  // namespace heliest_sim

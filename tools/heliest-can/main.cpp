// heliest-can: decode heliest's CAN frames from a candump capture or a live SocketCAN interface,
// and write synthetic captures for tests.
//
//   heliest-can decode --log FILE [--format messages|sensor-csv|sensor-csv2] [--out CSV]
//   heliest-can decode --can IFACE [--count N] [--idle-timeout SECONDS] [--format ...] [--out CSV]
//   heliest-can synth --seconds S --out FILE [--interface NAME] [--raw]
//
// decode writes one CSV row per message (fields in the codec's SI units, 17 significant digits, so
// that two decodes of the same frames compare byte for byte), or with --format sensor-csv (version 1)
// or sensor-csv2 (version 2: raw inputs, GPS accuracy and velocity) the sensor CSV that heliest-run
// --csv reads, and prints a summary to standard error: frames read, decoded,
// rejected by reason, time-tag checks, malformed lines, kernel drops, error frames by class.
#include <CLI/CLI.hpp>

#include "io/cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <variant>

#include "can/candump_log.hpp"
#include "can/capture.hpp"
#include "can/message_source.hpp"
#include "can/sensor_csv.hpp"
#include "can/sensor_csv_stream.hpp"
#include "can/socketcan.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/common/time.hpp"
#include "heliest_support/rng.hpp"

namespace {

using namespace heliest;

int usage(const char* why) {
  std::cerr << "heliest-can: " << why << " (heliest-can --help)\n";
  return 2;
}

const char* kColumns =
    "# ImuIncrement,time_tag_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\n"
    "# SystemStatus,time_tag_s,mode,validity,svs,pos_meas,vel_meas,fom,h_err_m,v_err_m,vel_err_mps\n"
    "# NavSolution,time_tag_s,lat_rad,lon_rad,alt_m,v_north_mps,v_east_mps,v_up_mps,pitch_rad,roll_rad,heading_rad\n"
    "# CompassYaw,time_tag_s,yaw_rad\n"
    "# Inclinometers,time_tag_s,roll_rad,pitch_rad\n"
    "# GpsFix,time_tag_s,lat_rad,lon_rad,alt_m,quality,satellites\n"
    "# AccelerometerVector,time_tag_s,accel_x_mps2,accel_y_mps2,accel_z_mps2\n"
    "# MagnetometerVector,time_tag_s,mag_x_gauss,mag_y_gauss,mag_z_gauss\n"
    "# GpsAccuracy,time_tag_s,h_acc_m,v_acc_m\n"
    "# GpsVelocity,time_tag_s,vn_mps,ve_mps,vd_mps,vel_acc_mps\n"
    "# ImuRate,time_tag_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2\n";

struct Row {
  std::string s;
  void add(double v) {
    char b[32];
    std::snprintf(b, sizeof b, ",%.17g", v);
    s += b;
  }
  void add(unsigned v) { s += "," + std::to_string(v); }
};

std::string csv_row(const can::AnyMessage& any) {
  Row r;
  std::visit([&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (!std::is_same_v<M, std::monostate>) {
      r.s = can::MessageTraits<M>::kName;
      r.add(m.time_tag.seconds());
    }
    if constexpr (std::is_same_v<M, can::ImuIncrement>) {
      for (double v : m.delta_theta) r.add(v);
      for (double v : m.delta_velocity) r.add(v);
    } else if constexpr (std::is_same_v<M, can::SystemStatus>) {
      for (unsigned v : {m.mode, m.validity, m.svs_tracked, m.position_measurements,
                         m.velocity_measurements, m.figure_of_merit})
        r.add(v);
      for (double v : {m.horizontal_error, m.vertical_error, m.velocity_error}) r.add(v);
    } else if constexpr (std::is_same_v<M, can::NavSolution>) {
      for (double v : {m.latitude, m.longitude, m.altitude, m.velocity_north, m.velocity_east,
                       m.velocity_up, m.pitch, m.roll, m.heading})
        r.add(v);
    } else if constexpr (std::is_same_v<M, can::CompassYaw>) {
      r.add(m.yaw);
    } else if constexpr (std::is_same_v<M, can::Inclinometers>) {
      r.add(m.roll);
      r.add(m.pitch);
    } else if constexpr (std::is_same_v<M, can::GpsFix>) {
      for (double v : {m.latitude, m.longitude, m.altitude}) r.add(v);
      r.add(unsigned{m.quality});
      r.add(unsigned{m.satellites});
    } else if constexpr (std::is_same_v<M, can::AccelerometerVector>) {
      for (double v : m.specific_force) r.add(v);
    } else if constexpr (std::is_same_v<M, can::MagnetometerVector>) {
      for (double v : m.field) r.add(v);
    } else if constexpr (std::is_same_v<M, can::GpsAccuracy>) {
      r.add(m.horizontal);
      r.add(m.vertical);
    } else if constexpr (std::is_same_v<M, can::GpsVelocity>) {
      for (double v : {m.velocity_north, m.velocity_east, m.velocity_down, m.accuracy}) r.add(v);
    } else if constexpr (std::is_same_v<M, can::ImuRate>) {
      for (double v : m.rate) r.add(v);
      for (double v : m.specific_force) r.add(v);
    }
  }, any);
  return r.s;
}

int decode(std::unique_ptr<io::MessageSource> src, const std::string& name, long count,
           const std::string& format, std::ostream& out) {
  const bool sensor_csv = format == "sensor-csv";
  std::optional<io::SensorCsvV2Stream> csv2;
  if (format == "sensor-csv2") csv2.emplace(out);
  else out << (sensor_csv ? std::string(io::kSensorCsvHeader) + "\n" : std::string(kColumns));
  int rc = 0;
  io::Sample s;
  for (long n = 0; count < 0 || n < count;) {
    const io::SourceStatus st = src->next(s);
    if (st == io::SourceStatus::kSample) {
      if (csv2) csv2->add(s.message, s.time_us);
      else if (sensor_csv) io::write_sensor_csv_row(out, s.message);
      else out << csv_row(s.message) << '\n';
      ++n;
      continue;
    }
    if (st == io::SourceStatus::kIdle && count >= 0) {
      std::cerr << "heliest-can: " << name << " went quiet after " << n << " of " << count << " messages\n";
      rc = 3;
    } else if (st == io::SourceStatus::kFailed) {
      std::cerr << "heliest-can: " << name << ": " << src->error() << "\n";
      rc = 1;
    }
    break;
  }
  if (csv2) {
    csv2->finish();
    std::cerr << "heliest-can: sensor CSV version 2: rows " << csv2->rows() << ", messages without a row "
              << csv2->skipped() << " (3500, 3501, an accuracy or velocity without its fix, an increment "
              << "without an interval)\n";
  }
  out.flush();
  io::print_summary(std::cerr, "heliest-can: " + name, src->stats());
  return rc;
}

// A deterministic capture: 3502 at 100 Hz, compass and inclinometers at 10 Hz, GPS at 5 Hz and
// 3500 at 1 Hz, from a slow turn with noise. Stands in for a simulator capture in the tests.
int synth(double seconds, const std::string& path, const std::string& iface, bool raw) {
  std::ofstream out(path);
  if (!out) {
    std::cerr << "heliest-can: cannot write '" << path << "': " << std::strerror(errno) << "\n";
    return 1;
  }
  io::CaptureWriter cap(out, iface);
  heliest_support::Rng rng(2024);
  const auto n = [](heliest_support::Rng& g) { return g.normal(); };
  heliest_support::Rng raw_rng(12);  // --raw's own draws: the default capture stays as it was
  const long steps = std::lround(seconds * 100);
  for (long k = 0; k < steps; ++k) {
    const double t = k * 0.01;
    const can::TimeTag tt = can::TimeTag::from_us(100 * us_per_second + k * 10000);
    can::ImuIncrement imu;
    imu.time_tag = tt;
    imu.delta_theta[2] = 0.01 * 0.1 + 1e-5 * n(rng);
    imu.delta_velocity[2] = -g0 * 0.01 + 1e-3 * n(rng);
    cap.add(t, imu);
    if (k % 10 == 3) {
      can::CompassYaw y;
      y.time_tag = tt;
      y.yaw = 0.1 * t + 0.01 * n(rng);
      cap.add(t + 1e-6, y);
      can::Inclinometers inc;
      inc.time_tag = tt;
      inc.roll = 0.01 * n(rng);
      inc.pitch = 0.01 * n(rng);
      cap.add(t + 2e-6, inc);
      if (raw) {
        can::AccelerometerVector a;
        a.time_tag = tt;
        a.specific_force[0] = 0.01 * n(raw_rng), a.specific_force[1] = 0.02 * n(raw_rng);
        a.specific_force[2] = -g0 + 0.03 * n(raw_rng);
        cap.add(t + 2.1e-6, a);
        can::MagnetometerVector mv;
        mv.time_tag = tt;
        mv.field[0] = 0.21 + 1e-3 * n(raw_rng), mv.field[1] = 0.02 + 1e-3 * n(raw_rng);
        mv.field[2] = 0.43 + 1e-3 * n(raw_rng);
        cap.add(t + 2.2e-6, mv);
      }
    }
    if (raw) {
      can::ImuRate r;
      r.time_tag = tt;
      r.rate[0] = 1e-3 * n(raw_rng), r.rate[1] = 2e-3 * n(raw_rng), r.rate[2] = 0.1 + 1e-3 * n(raw_rng);
      r.specific_force[0] = 0.01 * n(raw_rng), r.specific_force[1] = -0.02 * n(raw_rng), r.specific_force[2] = -g0;
      cap.add(t + 0.5e-6, r);
    }
    if (k % 20 == 7) {
      can::GpsFix g;
      g.time_tag = tt;
      // About 7 cm of noise per axis, the simulator's and the Estimator's default GPS sigma.
      g.latitude = 0.5943 + 1.1e-8 * n(rng);
      g.longitude = -2.0637 + 1.3e-8 * n(rng);
      g.altitude = 100 + 0.07 * n(rng);
      g.quality = static_cast<std::uint16_t>(can::FixQuality::kDifferential);
      g.satellites = 8;
      if (raw) {  // the fix's accuracy and velocity, before it with its time tag
        can::GpsAccuracy a;
        a.time_tag = tt;
        a.horizontal = 0.5, a.vertical = 0.8;
        cap.add(t + 2.8e-6, a);
        can::GpsVelocity v;
        v.time_tag = tt;
        v.velocity_north = 0.01 * n(raw_rng), v.velocity_east = -0.02 * n(raw_rng), v.velocity_down = 0.03 * n(raw_rng);
        v.accuracy = 0.15;
        cap.add(t + 2.9e-6, v);
      }
      cap.add(t + 3e-6, g);
    }
    if (k % 100 == 50) {
      can::SystemStatus s;
      s.time_tag = tt;
      s.mode = static_cast<std::uint16_t>(can::NavMode::kAirNavigation);
      s.validity = can::kValidGpsMeasurement | can::kValidInsMeasurement | can::kValidGpsTime;
      s.svs_tracked = 8;
      cap.add(t + 4e-6, s);
    }
  }
  out.flush();
  return out.good() && cap.refused() == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string log, iface, out_path, interface = "can0", format = "messages";
  long count = -1;
  double idle = 2.0, seconds = 0;
  CLI::App app{"heliest-can: decode heliest's CAN frames (capture or live interface), write synthetic captures"};
  app.name("heliest-can");
  app.require_subcommand(1);
  CLI::App* dec = app.add_subcommand("decode", "decode a capture or a live interface to CSV");
  auto* in_log = dec->add_option("--log", log, "candump capture");
  auto* in_can = dec->add_option("--can", iface, "live SocketCAN interface");
  in_log->excludes(in_can);
  dec->add_option("--format", format,
                  "messages (one row per message), sensor-csv or sensor-csv2 (heliest-run --csv's input, version 1 or 2)")
      ->capture_default_str()->check(CLI::IsMember({"messages", "sensor-csv", "sensor-csv2"}));
  dec->add_option("--out", out_path, "CSV (default: standard output)");
  dec->add_option("--count", count, "live: stop after N messages");
  dec->add_option("--idle-timeout", idle, "live: stop after S seconds without frames")
      ->capture_default_str()->check(io::non_negative());
  CLI::App* syn = app.add_subcommand("synth", "write a deterministic synthetic capture");
  syn->add_option("--seconds", seconds, "length, s")->required()->check(io::positive());
  syn->add_option("--out", out_path, "capture file")->required();
  syn->add_option("--interface", interface, "interface name in the capture")->capture_default_str();
  bool raw = false;
  syn->add_flag("--raw", raw, "also the raw inputs: 4007 rates, 4003 accelerometer, 4004 magnetometer, 4005 and 4006 "
                              "(GPS accuracy and velocity) before each fix");
  if (const auto exit_status = io::parse_command_line(app, argc, argv)) return *exit_status;
  if (*syn) return synth(seconds, out_path, interface, raw);
  if (log.empty() == iface.empty()) return usage("decode needs exactly one of --log FILE or --can IFACE");
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) {
      std::cerr << "heliest-can: cannot write '" << out_path << "': " << std::strerror(errno) << "\n";
      return 1;
    }
  }
  std::ostream& out = out_path.empty() ? std::cout : file;
  std::string why;
  auto src = log.empty() ? io::open_interface(iface, static_cast<int>(idle * 1000), &why)
                         : io::open_capture(log, &why);
  if (!src) {
    std::cerr << "heliest-can: " << why << "\n";
    return 1;
  }
  if (!iface.empty()) std::cerr << "heliest-can: listening on " << iface << "\n";
  return decode(std::move(src), log.empty() ? iface : log, count, format, out);
}

// heliest-run: the Estimator as a program. Reads sensor messages from a live SocketCAN interface, a
// candump capture or a sensor CSV, runs the Estimator's fixed-rate loop on the message time tags
// (one step per 3502 increment), writes the estimate as CSV and optionally publishes it as 3501.
// See README.md beside this file.
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "can/estimator_input.hpp"
#include "can/message_source.hpp"
#include "can/socketcan.hpp"
#include "heliest/can/codec.hpp"
#include "can/local_frame.hpp"
#include "heliest/estimator/estimator.hpp"

namespace {

using namespace heliest;
using Est = Estimator<double>;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage(const std::string& why) {
  std::cerr << "heliest-run: " << why << "\n"
            << "usage: heliest-run (--can IFACE | --log FILE | --csv FILE) [options]\n"
            << "  --out FILE             estimate CSV (default: standard output)\n"
            << "  --publish IFACE        send the estimate as 3501 frames\n"
            << "  --publish-rate HZ      3501 rate (default 10)\n"
            << "  --origin LAT,LON,ALT   NED origin, degrees and metres (default: the first GPS fix)\n"
            << "  --idle-timeout S       live input: stop after S seconds without frames (default: never)\n";
  return 2;
}

constexpr const char* kHeader =
    "time_s,mode,roll_rad,pitch_rad,yaw_rad,gyro_bias_x_radps,gyro_bias_y_radps,gyro_bias_z_radps,"
    "north_m,east_m,down_m,v_north_mps,v_east_mps,v_down_mps,flags\n";

const char* mode_name(EstimatorMode m) {
  switch (m) {
    case EstimatorMode::waiting_for_attitude: return "waiting_for_attitude";
    case EstimatorMode::waiting_for_position: return "waiting_for_position";
    case EstimatorMode::navigating: return "navigating";
  }
  return "?";
}

// %.17g: two runs on the same input compare byte for byte.
void put(std::string& s, double v) {
  char b[32];
  std::snprintf(b, sizeof b, ",%.17g", v);
  s += b;
}

std::string estimate_row(const Estimate<double>& e) {
  std::string s;
  char b[32];
  std::snprintf(b, sizeof b, "%.6f,", static_cast<double>(e.time_us) * 1e-6);
  s = b;
  s += mode_name(e.mode);
  for (double v : {e.euler.phi, e.euler.theta, e.euler.psi}) put(s, v);
  for (int i = 0; i < 3; ++i) put(s, e.gyro_bias[i]);
  for (int i = 0; i < 3; ++i) put(s, e.position[i]);
  for (int i = 0; i < 3; ++i) put(s, e.velocity[i]);
  s += "," + std::to_string(e.flags_now | e.flags_latched) + "\n";
  return s;
}

bool parse_origin(const std::string& v, can::Geodetic& g) {
  double lat, lon, alt;
  char extra;
  if (std::sscanf(v.c_str(), "%lf,%lf,%lf%c", &lat, &lon, &alt, &extra) != 3) return false;
  if (!(std::abs(lat) <= 90) || !(std::abs(lon) <= 180) || !std::isfinite(alt)) return false;
  g = {lat * can::kPi / 180, lon * can::kPi / 180, alt};
  return true;
}

struct RunCounts {
  std::uint64_t not_inputs = 0;      // 3500 / 3501 messages: not estimator inputs
  std::uint64_t no_fix = 0;          // 4002 with fix quality 0
  std::uint64_t before_zero = 0;     // time tags before 0 s: no microsecond clock for them
  std::uint64_t published = 0, publish_failures = 0, publish_saturated = 0;
  std::string last_publish_error;
};

// Live input takes the sensor block only (0x100-0x11F), not 3501 output, its own or another's.
can_io::SocketOptions sensor_filter() {
  can_io::SocketOptions o;
  o.filters.assign(1, can_io::Filter{can::kHeliestCanIdBase, can::kSensorCanIdMask});
  return o;
}

const char* health_name(SensorHealth h) {
  switch (h) {
    case SensorHealth::ok: return "ok";
    case SensorHealth::timed_out: return "timed out";
    case SensorHealth::failed: return "failed";
    case SensorHealth::stuck: return "stuck";
  }
  return "?";
}

void print_sensor(std::ostream& out, const char* name, const SensorStatus& s) {
  out << "heliest-run: " << name << ": " << health_name(s.health()) << "; received " << s.received << ", fused "
      << s.fused << ", gated " << s.gated << ", invalid " << s.invalid << ", saturated " << s.saturated
      << ", stale " << s.stale << ", out of order " << s.out_of_order << ", unused " << s.unused << ", isolated "
      << s.isolated << ", stuck " << s.stuck << ", dropped " << s.dropped << "; failures " << s.failures
      << ", recoveries " << s.recoveries << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string can_if, log, csv, out_path, publish_if;
  double publish_rate = 10, idle_s = 0;
  std::optional<can::Geodetic> origin;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage("option " + a + " needs a value");
    const std::string v = argv[++i];
    auto number = [&](double& x) {
      char* end = nullptr;
      x = std::strtod(v.c_str(), &end);
      return !v.empty() && !*end && std::isfinite(x);
    };
    if (a == "--can") can_if = v;
    else if (a == "--log") log = v;
    else if (a == "--csv") csv = v;
    else if (a == "--out") out_path = v;
    else if (a == "--publish") publish_if = v;
    else if (a == "--publish-rate" && !number(publish_rate)) return usage("--publish-rate: '" + v + "' is not a number");
    else if (a == "--idle-timeout" && !number(idle_s)) return usage("--idle-timeout: '" + v + "' is not a number");
    else if (a == "--publish-rate" || a == "--idle-timeout") continue;
    else if (a == "--origin") {
      can::Geodetic g;
      if (!parse_origin(v, g)) return usage("--origin wants LAT,LON,ALT in degrees and metres, got '" + v + "'");
      origin = g;
    } else {
      return usage("unknown option " + a);
    }
  }
  if (!can_if.empty() + !log.empty() + !csv.empty() != 1)
    return usage("give exactly one input: --can IFACE, --log FILE or --csv FILE");
  if (!(publish_rate > 0) || !(idle_s >= 0)) return usage("--publish-rate must be > 0 and --idle-timeout >= 0");

  std::string why;
  const std::string input = !can_if.empty() ? can_if : !log.empty() ? log : csv;
  constexpr int kPollMs = 200;  // live input: how often a stop request is looked at
  std::unique_ptr<can_io::MessageSource> src =
      !can_if.empty() ? can_io::open_interface(can_if, kPollMs, &why, sensor_filter())
      : !log.empty()  ? can_io::open_capture(log, &why)
                      : can_io::open_sensor_csv(csv, &why);
  if (!src) {
    std::cerr << "heliest-run: " << why << "\n";
    return 1;
  }
  can_io::CanSocket publisher;
  if (!publish_if.empty()) {
    const can_io::Status st = publisher.open(publish_if, can_io::SocketOptions::send_only());
    if (!st.ok) {
      std::cerr << "heliest-run: --publish: " << st.message << "\n";
      return 1;
    }
  }
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) {
      std::cerr << "heliest-run: cannot write '" << out_path << "': " << std::strerror(errno) << "\n";
      return 1;
    }
  }
  std::ostream& out = out_path.empty() ? std::cout : file;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!can_if.empty()) std::cerr << "heliest-run: listening on " << can_if << "\n";

  Est est;
  std::optional<can::LocalFrame> frame;
  if (origin) frame.emplace(*origin);
  RunCounts counts;
  const auto publish_every = static_cast<std::uint64_t>(std::max(1.0, std::round(100.0 / publish_rate)));
  out << kHeader;

  int rc = 0;
  double idle = 0;
  can_io::Sample s;
  while (!g_stop) {
    const can_io::SourceStatus st = src->next(s);
    if (st == can_io::SourceStatus::kEnd) break;
    if (st == can_io::SourceStatus::kFailed) {
      std::cerr << "heliest-run: " << input << ": " << src->error() << "\n";
      rc = 1;
      break;
    }
    if (st == can_io::SourceStatus::kIdle) {
      idle += kPollMs * 1e-3;
      if (idle_s > 0 && idle >= idle_s) break;
      continue;
    }
    idle = 0;
    if (s.time_s < 0) {
      ++counts.before_zero;
      continue;
    }
    const auto t_us = static_cast<std::uint64_t>(std::llround(s.time_s * 1e6));
    const can_io::InputKind kind = can_io::push_message(est, s.message, t_us, frame);
    if (kind == can_io::InputKind::kNoFix) ++counts.no_fix;
    if (kind == can_io::InputKind::kNotInput) ++counts.not_inputs;
    if (kind == can_io::InputKind::kImu) {
      // The fixed-rate loop: one step per increment; now = the latest time tag (no other clock here).
      const Estimate<double>& e = est.step(static_cast<TimeUs>(t_us));
      out << estimate_row(e);
      if (publisher.is_open() && e.steps % publish_every == 0 && frame &&
          e.mode == EstimatorMode::navigating) {
        const can::Geodetic g = frame->to_geodetic({e.position[0], e.position[1], e.position[2]});
        can::NavSolution nav;
        nav.time_tag.raw = can::TimeTag::from_seconds(static_cast<double>(e.time_us) * 1e-6).raw;
        nav.latitude = g.latitude;
        nav.longitude = g.longitude;
        nav.altitude = g.altitude;
        nav.velocity_north = e.velocity[0];
        nav.velocity_east = e.velocity[1];
        nav.velocity_up = -e.velocity[2];
        nav.roll = e.euler.phi;
        nav.pitch = e.euler.theta;
        nav.heading = e.euler.psi;
        can::Frame f;
        const can::EncodeStatus es = can::encode(nav, f);
        if (es == can::EncodeStatus::kSaturated) ++counts.publish_saturated;
        const can_io::Status ps = es == can::EncodeStatus::kNotFinite
                                      ? can_io::Status{false, 0, "estimate is not finite"}
                                      : publisher.send(f, 20);
        if (ps.ok) {
          ++counts.published;
        } else {
          ++counts.publish_failures;
          counts.last_publish_error = ps.message;
        }
      }
    }
  }
  out.flush();

  const can_io::SourceStats& ss = src->stats();
  const Estimate<double>& e = est.estimate();
  can_io::print_summary(std::cerr, "heliest-run: " + input, ss);
  std::cerr << "heliest-run: estimator: steps " << e.steps << ", mode " << mode_name(e.mode)
            << ", IMU gaps bridged " << e.imu_gaps << ", re-initialisations " << e.reinitialisations
            << ", covariance repairs " << e.covariance_repairs << ", attitude resets " << e.attitude_resets
            << ", translation resets " << e.translation_resets << ", flags 0x" << std::hex << (e.flags_now | e.flags_latched) << std::dec
            << "\n";
  print_sensor(std::cerr, "imu", e.imu);
  print_sensor(std::cerr, "inclinometers", e.inclinometer);
  print_sensor(std::cerr, "compass", e.compass);
  print_sensor(std::cerr, "gps", e.gps);
  std::cerr << "heliest-run: measurements gated out " << e.inclinometer.gated + e.compass.gated + e.gps.gated
            << "; samples dropped " << ss.time.missing_increments + e.imu.dropped + e.inclinometer.dropped +
                                            e.compass.dropped + e.gps.dropped
            << " (lost increments " << ss.time.missing_increments << ", estimator rings full "
            << e.imu.dropped + e.inclinometer.dropped + e.compass.dropped + e.gps.dropped << ")\n";
  std::cerr << "heliest-run: not estimator inputs " << counts.not_inputs << ", GPS without a fix " << counts.no_fix
            << ", time tags before 0 s " << counts.before_zero << "\n";
  if (publisher.is_open()) {
    std::cerr << "heliest-run: published 3501 frames " << counts.published << " on " << publish_if
              << ", failures " << counts.publish_failures << ", saturated " << counts.publish_saturated << "\n";
    if (counts.publish_failures) std::cerr << "heliest-run: last publish error: " << counts.last_publish_error << "\n";
  }
  if (rc == 0 && e.imu.received == 0) {
    std::cerr << "heliest-run: " << input << " holds no usable 3502 increments (the Estimator's base "
              << "input); nothing was estimated\n";
    rc = 1;
  }
  return rc;
}

#include "heliest_sim/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>

#include "heliest_sim/parse.hpp"

namespace heliest_sim {

namespace {
bool fail_empty(const std::string& key, std::string& error) {
  error = "--" + key + " needs a value";
  return false;
}
}  // namespace

namespace {

constexpr double kDeg = heliest::deg;

bool to_double(const std::string& s, double& v) { return parse_finite(s, v); }

bool to_u64(const std::string& s, std::uint64_t& v) {
  if (s.empty() || s[0] == '-') return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoull(s.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}

bool to_vec3(const std::string& s, Vec3& v) {
  std::stringstream ss(s);
  std::string a, b, c, rest;
  if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',') || !std::getline(ss, c, ',')) return false;
  if (std::getline(ss, rest, ',')) return false;
  return to_double(a, v.x()) && to_double(b, v.y()) && to_double(c, v.z());
}

// Flags taking no value.
bool is_switch(const std::string& k) { return k == "help" || k == "pendulous"; }

}  // namespace

void print_usage(std::ostream& os) {
  os << "usage: heliest-sim [options]            run the paper's scenario, CSV time series on stdout\n"
        "       heliest-sim --trim SPEED           print the level-flight trim at SPEED m/s as CSV\n"
        "options (also as 'key = value' lines in a scenario file):\n"
        "  --scenario FILE        read options from FILE\n"
        "  --duration S           run length (default 5 s)\n"
        "  --dt S                 fixed RK4 step (default 0.002 s)\n"
        "  --seed N               random seed (default 1)\n"
        "  --feedback SRC         truth | sensors | estimator | dead_reckoning (default truth)\n"
        "  --align HOW            estimator start: sensors (aligns from the first samples, default)\n"
        "                         or truth (filters and dead reckoning start at the true state)\n"
        "  --theta-cmd DEG --phi-cmd DEG --psi-cmd DEG --h-cmd M   commands (default 20, -30, 0, 0)\n"
        "  --step-start S --step-duration S                       smooth step timing (0.5, 1.5)\n"
        "  --control-rate HZ --log-rate HZ                         (100, 100)\n"
        "  --imu-rate HZ --inclinometer-rate HZ --compass-rate HZ --gps-rate HZ   (100, 10, 10, 1)\n"
        "  --gps-latency S        GPS arrival delay (default 0)\n"
        "  --sigma-r R --sigma-w W  gyro noise, (deg/s)/sqrt(Hz) and (deg/s)/sqrt(s) (0.009, 0.0005012)\n"
        "  --gyro-bias X,Y,Z      initial gyro bias, deg/s (default 0,0,0)\n"
        "  --sigma-q Q            accelerometer noise, m/s/sqrt(s) (0.05)\n"
        "  --sigma-attitude S     compass and inclinometers, rad (0.01)\n"
        "  --sigma-gps S          GPS position, m (0.07)\n"
        "  --pendulous            inclinometers sense the direction of specific force\n"
        "  --out FILE             time series CSV (default: standard output)\n"
        "  --samples FILE         every sensor sample as CSV\n"
        "  --capture FILE         every sensor sample as C-MIGITS-style CAN frames, a candump log\n"
        "                         (simulation clock; for canplayer and heliest-run --log)\n"
        "  --origin LAT,LON,ALT   GPS origin of the capture, deg, deg, m (34.0205,-118.2856,60)\n"
        "  --interface NAME       interface name in the capture (can0)\n"
        "long flights (sim/include/heliest_sim/guidance.hpp):\n"
        "  --guidance legs|off    legs: a position-velocity outer loop flies hover and cruise legs\n"
        "                         (a square: north, east, south, west) instead of the step (off)\n"
        "  --hover-leg S --cruise-leg S --cruise-speed M/S          legs (300, 300, 10)\n"
        "faults (faults.hpp; --fault repeats, as do 'fault = SPEC' lines):\n"
        "  --fault outage:SENSOR:START:END | stuck:SENSOR:START:END   SENSOR imu|inclinometer|compass|gps\n"
        "  --fault spike:SENSOR:TIME:SIZE   one sample off by SIZE (deg, gps m, imu deg/s)\n"
        "  --fault bias:gyro:TIME:X,Y,Z     gyro bias step, deg/s\n"
        "  --can-drop P --can-corrupt P      drop / corrupt (one bit) each captured frame with probability P\n"
        "  --can-fault-seed N                seed of the frame faults (default 1)\n";
}

bool apply_option(const std::string& key, const std::string& value, CliOptions& o, std::string& err) {
  ScenarioConfig& c = o.scenario;
  SensorConfig& s = c.sensors;
  double d = 0;
  auto num = [&](double& target, double scale = 1.0) {
    if (!to_double(value, d)) {
      err = "--" + key + ": '" + value + "' is not a number";
      return false;
    }
    target = d * scale;
    return true;
  };
  if (key == "duration") return num(c.duration);
  if (key == "dt") return num(c.dt);
  if (key == "seed") {
    if (!to_u64(value, c.seed)) {
      err = "--seed: '" + value + "' is not a non-negative integer";
      return false;
    }
    return true;
  }
  if (key == "feedback") {
    if (!parse_feedback(value, c.feedback)) {
      err = "--feedback: '" + value + "' is not one of truth, sensors, estimator, dead_reckoning";
      return false;
    }
    return true;
  }
  if (key == "align") {
    if (!parse_alignment(value, c.alignment)) {
      err = "--align: '" + value + "' is not one of sensors, truth";
      return false;
    }
    return true;
  }
  if (key == "theta-cmd") return num(c.theta_cmd, kDeg);
  if (key == "phi-cmd") return num(c.phi_cmd, kDeg);
  if (key == "psi-cmd") return num(c.psi_cmd, kDeg);
  if (key == "h-cmd") return num(c.h_cmd);
  if (key == "step-start") return num(c.step_start);
  if (key == "step-duration") return num(c.step_duration);
  if (key == "control-rate") return num(c.control_rate);
  if (key == "log-rate") return num(c.log_rate);
  if (key == "imu-rate") return num(s.imu_rate);
  if (key == "inclinometer-rate") return num(s.inclinometer_rate);
  if (key == "compass-rate") return num(s.compass_rate);
  if (key == "gps-rate") return num(s.gps_rate);
  if (key == "gps-latency") return num(s.gps_latency);
  if (key == "sigma-r") return num(s.sigma_r, kDeg);
  if (key == "sigma-w") return num(s.sigma_w, kDeg);
  if (key == "sigma-q") return num(s.sigma_q);
  if (key == "sigma-attitude") return num(s.sigma_attitude);
  if (key == "sigma-gps") return num(s.sigma_gps);
  if (key == "gyro-bias") {
    Vec3 b;
    if (!to_vec3(value, b)) {
      err = "--gyro-bias: '" + value + "' is not X,Y,Z";
      return false;
    }
    s.gyro_initial_bias = b * kDeg;
    return true;
  }
  if (key == "pendulous") {
    if (value == "true" || value == "1" || value == "yes") s.inclinometer_mode = InclinometerMode::kPendulous;
    else if (value == "false" || value == "0" || value == "no") s.inclinometer_mode = InclinometerMode::kAttitude;
    else {
      err = "pendulous: '" + value + "' is not true/false";
      return false;
    }
    return true;
  }
  // Guidance (long flights).
  GuidanceConfig& g = c.guidance;
  if (key == "guidance") {
    if (value != "legs" && value != "off") {
      err = "--guidance: '" + value + "' is not one of legs, off";
      return false;
    }
    g.enabled = value == "legs";
    return true;
  }
  if (key == "hover-leg") return num(g.hover_leg);
  if (key == "cruise-leg") return num(g.cruise_leg);
  if (key == "cruise-speed") return num(g.cruise_speed);
  if (key == "out") {
    o.out = value;
    return true;
  }
  if (key == "samples") {
    o.samples_out = value;
    return true;
  }
  if (key == "capture") {
    if (value.empty()) return fail_empty(key, err);
    o.capture = value;
    return true;
  }
  if (key == "interface") {
    if (value.empty()) return fail_empty(key, err);
    o.capture_interface = value;
    return true;
  }
  if (key == "origin") {
    double lat = 0, lon = 0, alt = 0;
    char extra = 0;
    if (std::sscanf(value.c_str(), "%lf,%lf,%lf%c", &lat, &lon, &alt, &extra) != 3 || !(std::abs(lat) <= 90) ||
        !(std::abs(lon) <= 180) || !std::isfinite(alt)) {
      err = "--origin wants LAT,LON,ALT in degrees and metres, got '" + value + "'";
      return false;
    }
    o.origin_deg[0] = lat, o.origin_deg[1] = lon, o.origin_deg[2] = alt;
    return true;
  }
  if (key == "fault") {
    Fault f;
    if (!parse_fault(value, f, err)) return false;
    c.faults.faults.push_back(f);
    return true;
  }
  if (key == "can-drop" || key == "can-corrupt") {
    if (!parse_probability(value, key == "can-drop" ? c.faults.can.drop : c.faults.can.corrupt, err)) {
      err = "--" + key + ": " + err;
      return false;
    }
    return true;
  }
  if (key == "can-fault-seed") {
    if (!to_u64(value, c.faults.can.seed)) {
      err = "--can-fault-seed: '" + value + "' is not a non-negative integer";
      return false;
    }
    return true;
  }
  if (key == "trim") {
    double v = 0;
    if (!num(v)) return false;
    o.trim_speed = v;
    return true;
  }
  err = "unknown option '" + key + "'";
  return false;
}

bool read_scenario_file(const std::string& path, CliOptions& o, std::string& err) {
  std::ifstream in(path);
  if (!in) {
    err = "cannot open scenario file '" + path + "'";
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    auto trim = [](std::string t) {
      const auto a = t.find_first_not_of(" \t\r");
      const auto b = t.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    std::string key = trim(eq == std::string::npos ? line : line.substr(0, eq));
    std::string value = eq == std::string::npos ? (is_switch(key) ? "true" : "") : trim(line.substr(eq + 1));
    if (key == "scenario" || key == "help" || (eq == std::string::npos && !is_switch(key))) {
      err = path + ":" + std::to_string(n) + ": expected 'key = value', got '" + line + "'";
      return false;
    }
    std::string e;
    if (!apply_option(key, value, o, e)) {
      err = path + ":" + std::to_string(n) + ": " + e;
      return false;
    }
  }
  return true;
}

bool parse_cli(const std::vector<std::string>& args, CliOptions& o, std::string& err) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0 || a.size() < 3) {
      err = "unexpected argument '" + a + "' (options start with --)";
      return false;
    }
    std::string key = a.substr(2), value;
    const auto eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else if (key == "help") {
      o.help = true;
      continue;
    } else if (key == "pendulous") {
      value = "true";
    } else {
      if (i + 1 >= args.size()) {
        err = "--" + key + " needs a value";
        return false;
      }
      value = args[++i];
    }
    if (key == "scenario") {
      if (!read_scenario_file(value, o, err)) return false;
      continue;
    }
    if (!apply_option(key, value, o, err)) return false;
  }
  return true;
}

}  // namespace heliest_sim

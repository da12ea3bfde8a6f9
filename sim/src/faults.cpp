#include "heliest_sim/faults.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "heliest_support/parse.hpp"
#include "heliest_support/rng.hpp"

namespace heliest_sim {
namespace {

using heliest_support::parse_finite;
using heliest_support::parse_vec3;
using heliest_support::Rng;

constexpr double kDeg = heliest::deg;

bool number(const std::string& s, double& v) { return parse_finite(s, v); }

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

FaultSensor sensor_of(const SensorSample& s) { return static_cast<FaultSensor>(s.index()); }

// The value of a sample replaced by a held one; its times stay its own.
void hold(SensorSample& s, const SensorSample& held) {
  std::visit(
      [&](auto& v) {
        using T = std::decay_t<decltype(v)>;
        const T& h = std::get<T>(held);
        if constexpr (std::is_same_v<T, ImuSample>) {
          // The output registers freeze: the same increments per interval.
          v.delta_theta = h.delta_theta;
          v.delta_velocity = h.delta_velocity;
        } else if constexpr (std::is_same_v<T, InclinometerSample>) {
          v.roll = h.roll;
          v.pitch = h.pitch;
        } else if constexpr (std::is_same_v<T, CompassSample>) {
          v.yaw = h.yaw;
        } else {
          v.position = h.position;
          v.velocity = h.velocity;
        }
      },
      s);
}

void spike(SensorSample& s, double size) {
  std::visit(
      [&](auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, ImuSample>) v.delta_theta.x() += size * v.dt;
        else if constexpr (std::is_same_v<T, InclinometerSample>) v.roll += size;
        else if constexpr (std::is_same_v<T, CompassSample>) v.yaw = heliest::wrap_pi(v.yaw + size);
        else v.position.x() += size;
      },
      s);
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::kOutage: return "outage";
    case FaultKind::kStuck: return "stuck";
    case FaultKind::kSpike: return "spike";
    case FaultKind::kBiasJump: return "bias";
  }
  return "?";
}

const char* to_string(FaultSensor s) {
  switch (s) {
    case FaultSensor::kImu: return "imu";
    case FaultSensor::kInclinometer: return "inclinometer";
    case FaultSensor::kCompass: return "compass";
    case FaultSensor::kGps: return "gps";
  }
  return "?";
}

bool parse_fault(const std::string& spec, Fault& f, std::string& err) {
  const std::vector<std::string> p = split(spec, ':');
  const auto fail = [&](const std::string& why) {
    err = "fault '" + spec + "': " + why +
          " (want outage|stuck:SENSOR:START:END, spike:SENSOR:TIME:SIZE or bias:gyro:TIME:X,Y,Z)";
    return false;
  };
  if (p.size() != 4) return fail("expected 4 fields separated by ':', got " + std::to_string(p.size()));
  f = Fault{};
  bool known = false;
  for (FaultKind k : {FaultKind::kOutage, FaultKind::kStuck, FaultKind::kSpike, FaultKind::kBiasJump}) {
    if (p[0] == to_string(k)) f.kind = k, known = true;
  }
  if (!known) return fail("unknown kind '" + p[0] + "'");
  if (f.kind == FaultKind::kBiasJump) {
    if (p[1] != "gyro") return fail("a bias jump is for the gyro, not '" + p[1] + "'");
    f.sensor = FaultSensor::kImu;
  } else {
    known = false;
    for (FaultSensor s : {FaultSensor::kImu, FaultSensor::kInclinometer, FaultSensor::kCompass, FaultSensor::kGps}) {
      if (p[1] == to_string(s)) f.sensor = s, known = true;
    }
    if (!known) return fail("unknown sensor '" + p[1] + "' (imu, inclinometer, compass, gps)");
  }
  if (!number(p[2], f.start) || f.start < 0) return fail("time '" + p[2] + "' is not a number >= 0");
  switch (f.kind) {
    case FaultKind::kOutage:
    case FaultKind::kStuck:
      if (!number(p[3], f.end)) return fail("end '" + p[3] + "' is not a number");
      if (!(f.end > f.start)) return fail("end must be after start");
      return true;
    case FaultKind::kSpike: {
      double v = 0;
      if (!number(p[3], v)) return fail("size '" + p[3] + "' is not a number");
      f.size = f.sensor == FaultSensor::kGps ? v : v * kDeg;
      f.end = f.start;
      return true;
    }
    case FaultKind::kBiasJump: {
      if (!parse_vec3(p[3], f.bias)) return fail("bias '" + p[3] + "' is not X,Y,Z in deg/s");
      f.bias *= kDeg;
      f.end = f.start;
      return true;
    }
  }
  return fail("unhandled kind");
}

bool parse_probability(const std::string& text, double& out, std::string& err) {
  if (!number(text, out) || out < 0 || out > 1) {
    err = "'" + text + "' is not a probability in [0, 1]";
    return false;
  }
  return true;
}

FaultInjector::FaultInjector(std::vector<Fault> faults)
    : faults_(std::move(faults)), spent_(faults_.size(), false), holding_(faults_.size(), false),
      held_(faults_.size()) {}

Vec3 FaultInjector::bias_offset(double t) const {
  Vec3 b = Vec3::Zero();
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::kBiasJump && t >= f.start) b += f.bias;
  }
  return b;
}

bool FaultInjector::apply_one(SensorSample& s) {
  const double t = valid_time(s);
  const FaultSensor which = sensor_of(s);
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.sensor != which) continue;
    const bool inside = t >= f.start && t < f.end;
    switch (f.kind) {
      case FaultKind::kOutage:
        if (inside) {
          ++counts_.removed;
          return false;
        }
        break;
      case FaultKind::kStuck:
        if (!inside) break;
        if (!holding_[i]) {
          holding_[i] = true;
          held_[i] = s;
        } else {
          hold(s, held_[i]);
          ++counts_.stuck;
        }
        break;
      case FaultKind::kSpike:
        if (!spent_[i] && t >= f.start) {
          spent_[i] = true;
          spike(s, f.size);
          ++counts_.spiked;
        }
        break;
      case FaultKind::kBiasJump: {
        // The part of the increment's interval after the jump carries the new bias.
        auto& imu = std::get<ImuSample>(s);
        const double after = t - std::max(f.start, t - imu.dt);
        if (after > 0) {
          imu.delta_theta += f.bias * after;
          ++counts_.biased;
        }
        break;
      }
    }
  }
  return true;
}

void FaultInjector::apply(std::vector<SensorSample>& samples) {
  if (faults_.empty()) return;
  samples.erase(std::remove_if(samples.begin(), samples.end(), [&](SensorSample& s) { return !apply_one(s); }),
                samples.end());
}

std::string apply_can_faults(const std::string& log, const CanFaults& c, CanFaultCounts& n) {
  Rng rng(c.seed, 7);
  std::string out;
  out.reserve(log.size());
  std::size_t pos = 0;
  while (pos < log.size()) {
    std::size_t eol = log.find('\n', pos);
    if (eol == std::string::npos) eol = log.size();
    std::string line = log.substr(pos, eol - pos);
    pos = eol + 1;
    const std::size_t hash = line.find("##");
    if (hash == std::string::npos) {  // not an FD frame line: passed through
      out += line + "\n";
      continue;
    }
    ++n.frames;
    // Two draws per frame whatever happens, so one rate does not shift the other's choices.
    const double u_drop = rng.uniform(), u_corrupt = rng.uniform();
    const std::uint64_t pick = rng.next();
    if (u_drop < c.drop) {
      ++n.dropped;
      continue;
    }
    const std::size_t data = hash + 3;  // after "##" and the flags digit
    const std::size_t bytes = line.size() > data ? (line.size() - data) / 2 : 0;
    if (u_corrupt < c.corrupt && bytes >= 6) {
      // Message bytes: 10 header + 2N data + 2 checksum, N from word 3 (bytes 4-5); the padding
      // after them is unchecked, so a flip there would go unnoticed.
      const auto byte_at = [&](std::size_t i) {
        return hex_value(line[data + 2 * i]) << 4 | hex_value(line[data + 2 * i + 1]);
      };
      const int words = byte_at(4) | byte_at(5) << 8;
      const std::size_t used = std::min<std::size_t>(bytes, std::size_t(12 + 2 * std::max(0, words)));
      const std::size_t bit = std::size_t(pick % (used * 8));
      const std::size_t digit = data + 2 * (bit / 8) + ((bit % 8) < 4 ? 1 : 0);  // low nibble is the 2nd digit
      const int v = hex_value(line[digit]) ^ (1 << (bit % 4));
      line[digit] = "0123456789ABCDEF"[v];
      ++n.corrupted;
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace heliest_sim

// The sensor CSV version 2: its header, rows and writer (sensor_csv.hpp; docs/can-frames.md). The
// same format as the Python side (tools/heliest_tools/sensor_csv.py), which the importers write.
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "can/sensor_csv.hpp"
#include "heliest/common/constants.hpp"
#include "heliest_support/parse.hpp"  // the one number parser

namespace heliest::io {
namespace {

enum Col {
  kTime, kKind, kDt, kDthX, kDthY, kDthZ, kDvX, kDvY, kDvZ, kGyroX, kGyroY, kGyroZ, kAccX, kAccY, kAccZ,
  kMagX, kMagY, kMagZ, kLat, kLon, kAlt, kHAcc, kVAcc, kVn, kVe, kVd, kVelAcc, kQuality, kSats, kYaw,
  kRoll, kPitch, kCols
};
const char* const kNames[kCols] = {
    "time_us", "kind", "dt_s", "dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad", "dv_x_mps", "dv_y_mps",
    "dv_z_mps", "gyro_x_radps", "gyro_y_radps", "gyro_z_radps", "accel_x_mps2", "accel_y_mps2",
    "accel_z_mps2", "mag_x_gauss", "mag_y_gauss", "mag_z_gauss", "lat_deg", "lon_deg", "alt_m",
    "h_acc_m", "v_acc_m", "vn_mps", "ve_mps", "vd_mps", "vel_acc_mps", "fix_quality", "satellites",
    "yaw_rad", "roll_rad", "pitch_rad"};

// The kinds, in the order of their index in SensorCsvReader's per-kind time check.
enum Kind { kImu, kImuRate, kAccelerometer, kMagnetometer, kGps, kCompass, kInclinometers, kKinds };
const char* const kKindNames[kKinds] = {"imu", "imu_rate", "accelerometer", "magnetometer",
                                        "gps", "compass", "inclinometers"};

constexpr TimeUs kTagSpanUs = (TimeUs{1} << 20) * us_per_second;  // DF@20's range, +-2^20 s

// A message's DF@20 time tag for time t: t itself when it fits, else t modulo 2^20 s.
can::TimeTag tag_of(TimeUs t) {
  constexpr TimeUs span = kTagSpanUs;
  return can::TimeTag::from_us(t > -span && t < span ? t : t % span);
}

std::string cell17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string col(int c) { return std::string("column '") + kNames[c] + "'"; }

}  // namespace

const char* const kSensorCsvV2Magic = "# heliest-sensor-csv 2";
const char* const kSensorCsvV2Header =
    "time_us,kind,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,gyro_x_radps,"
    "gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2,mag_x_gauss,mag_y_gauss,mag_z_gauss,"
    "lat_deg,lon_deg,alt_m,h_acc_m,v_acc_m,vn_mps,ve_mps,vd_mps,vel_acc_mps,fix_quality,satellites,yaw_rad,"
    "roll_rad,pitch_rad";

void SensorCsvReader::comment_v2(const std::string& line) {
  // "# origin LAT_DEG LON_DEG ALT_M": the NED origin of the log's reference estimate.
  const auto words = sensor_csv_detail::split([&] {
    std::string s = line.substr(1);
    for (char& c : s)
      if (c == ' ' || c == '\t') c = ',';
    return s;
  }());
  std::vector<std::string> w;
  for (const auto& x : words)
    if (!x.empty()) w.push_back(x);
  if (w.empty() || w[0] != "origin") return;
  std::array<double, 3> o{};
  if (w.size() != 4 || !heliest_support::parse_finite(w[1], o[0]) || !heliest_support::parse_finite(w[2], o[1]) ||
      !heliest_support::parse_finite(w[3], o[2]) || std::fabs(o[0]) > 90 || std::fabs(o[1]) > 180) {
    error("origin line: wants '# origin LAT_DEG LON_DEG ALT_M' (latitude within +-90, longitude within +-180); "
          "ignored");
    return;
  }
  origin_deg_ = o;
}

bool SensorCsvReader::header_v2(const std::vector<std::string>& cells) {
  column_of_.assign(kCols, -1);
  header_cells_ = cells.size();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    int found = -1;
    for (int c = 0; c < kCols; ++c)
      if (cells[i] == kNames[c]) found = c;
    const std::string where = "header, column " + std::to_string(i + 1) + ": ";
    if (found < 0) {
      error(where + "unknown column '" + cells[i] + "' (the version 2 columns are: " + kSensorCsvV2Header + ")");
      return false;
    }
    if (column_of_[static_cast<std::size_t>(found)] >= 0) {
      error(where + "column '" + cells[i] + "' named twice");
      return false;
    }
    column_of_[static_cast<std::size_t>(found)] = static_cast<int>(i);
  }
  for (int c : {kTime, kKind})
    if (column_of_[static_cast<std::size_t>(c)] < 0) {
      error(std::string("header lacks the column ") + kNames[c]);
      return false;
    }
  last_time_.assign(kKinds, 0);
  seen_kind_.assign(kKinds, false);
  return true;
}

bool SensorCsvReader::parse_row_v2(const std::vector<std::string>& cells, std::string& why) {
  if (cells.size() != header_cells_)
    return why = std::to_string(cells.size()) + " fields, the header has " + std::to_string(header_cells_), false;
  const auto present = [&](int c) { return column_of_[static_cast<std::size_t>(c)] >= 0; };
  const auto cell = [&](int c) -> const std::string& {
    static const std::string empty;
    return present(c) ? cells[static_cast<std::size_t>(column_of_[static_cast<std::size_t>(c)])] : empty;
  };
  bool used[kCols] = {};
  used[kTime] = used[kKind] = true;
  // A number the row needs: present in the header, not empty, finite.
  const auto number = [&](int c, double& v) {
    used[c] = true;
    if (!present(c)) return why = col(c) + ": a " + cell(kKind) + " row needs it, the header lacks it", false;
    const std::string& s = cell(c);
    if (!heliest_support::parse_finite(s, v))
      return why = col(c) + (s.empty() ? ": empty" : ": not a finite number: '" + s + "'"), false;
    return true;
  };
  // A number the row may leave empty (has = false then).
  const auto optional = [&](int c, double& v, bool& has) {
    used[c] = true;
    has = !cell(c).empty();
    return !has || number(c, v);
  };
  const auto positive = [&](int c, double v, const char* empty_means) {
    if (v > 0) return true;
    why = col(c) + ": must be > 0, got " + cell(c) + " (" + empty_means + ")";
    return false;
  };
  const auto count = [&](int c, std::uint16_t& v, bool may_be_empty) {
    double d = 0;
    bool has = true;
    if (!(may_be_empty ? optional(c, d, has) : number(c, d))) return false;
    if (d < 0 || d > 65535 || d != std::floor(d)) return why = col(c) + ": must be a whole number 0-65535", false;
    v = static_cast<std::uint16_t>(d);
    return true;
  };
  const auto vec3 = [&](int c0, double* v) { return number(c0, v[0]) && number(c0 + 1, v[1]) && number(c0 + 2, v[2]); };

  // time_us: a signed decimal integer (the one parser's parse_i64).
  const std::string& ts = cell(kTime);
  TimeUs t = 0;
  if (!heliest_support::parse_i64(ts, t))
    return why = col(kTime) + (ts.empty() ? ": empty" : ": not a whole number of microseconds: '" + ts + "'"), false;

  int kind = -1;
  for (int k = 0; k < kKinds; ++k)
    if (cell(kKind) == kKindNames[k]) kind = k;
  if (kind < 0)
    return why = col(kKind) + ": unknown kind '" + cell(kKind) +
                 "' (imu, imu_rate, accelerometer, magnetometer, gps, compass or inclinometers)", false;

  const can::TimeTag tag = tag_of(t);
  SensorRecord r;
  r.time_us = t;
  r.line = line_;
  pending_n_ = 0;
  bool ok = true;
  switch (kind) {
    case kImu: {
      can::ImuIncrement m;
      m.time_tag = tag;
      ok = number(kDt, r.dt_s) && positive(kDt, r.dt_s, "the increment's interval") &&
           vec3(kDthX, m.delta_theta) && vec3(kDvX, m.delta_velocity);
      r.message = m;
      break;
    }
    case kImuRate: {
      can::ImuRate m;
      m.time_tag = tag;
      ok = vec3(kGyroX, m.rate) && vec3(kAccX, m.specific_force);
      r.message = m;
      break;
    }
    case kAccelerometer: {
      can::AccelerometerVector m;
      m.time_tag = tag;
      ok = vec3(kAccX, m.specific_force);
      r.message = m;
      break;
    }
    case kMagnetometer: {
      can::MagnetometerVector m;
      m.time_tag = tag;
      ok = vec3(kMagX, m.field);
      r.message = m;
      break;
    }
    case kCompass: {
      can::CompassYaw m;
      m.time_tag = tag;
      ok = number(kYaw, m.yaw);
      r.message = m;
      break;
    }
    case kInclinometers: {
      can::Inclinometers m;
      m.time_tag = tag;
      ok = number(kRoll, m.roll) && number(kPitch, m.pitch);
      r.message = m;
      break;
    }
    case kGps: {
      can::GpsFix fix;
      fix.time_tag = tag;
      double lat = 0, lon = 0;
      ok = number(kLat, lat) && number(kLon, lon) && number(kAlt, fix.altitude);
      if (ok && std::fabs(lat) > 90) why = col(kLat) + ": beyond +-90 deg: " + cell(kLat), ok = false;
      if (ok && std::fabs(lon) > 180) why = col(kLon) + ": beyond +-180 deg: " + cell(kLon), ok = false;
      fix.latitude = lat * deg;
      fix.longitude = lon * deg;
      ok = ok && count(kQuality, fix.quality, false) && count(kSats, fix.satellites, true);
      // Accuracies: empty = not reported (the configured sigma is used); a value must be > 0.
      can::GpsAccuracy acc;
      acc.time_tag = tag;
      bool has_h = false, has_v = false;
      const char* acc_empty = "leave it empty when the receiver reports none";
      ok = ok && optional(kHAcc, acc.horizontal, has_h) && (!has_h || positive(kHAcc, acc.horizontal, acc_empty)) &&
           optional(kVAcc, acc.vertical, has_v) && (!has_v || positive(kVAcc, acc.vertical, acc_empty));
      // Velocity: all three components and its accuracy, or none of them.
      can::GpsVelocity vel;
      vel.time_tag = tag;
      bool has[4] = {};
      ok = ok && optional(kVn, vel.velocity_north, has[0]) && optional(kVe, vel.velocity_east, has[1]) &&
           optional(kVd, vel.velocity_down, has[2]) && optional(kVelAcc, vel.accuracy, has[3]);
      const bool any_vel = has[0] || has[1] || has[2] || has[3];
      if (ok && any_vel) {
        for (int i = 0; i < 4 && ok; ++i)
          if (!has[i]) {
            why = col(kVn + i) + ": empty, but the row gives a velocity: vn_mps, ve_mps, vd_mps and vel_acc_mps "
                                 "go together (all empty: no velocity)";
            ok = false;
          }
        ok = ok && positive(kVelAcc, vel.accuracy, "a velocity is used only with its accuracy");
      }
      if (!ok) break;
      if (has_h || has_v) {
        r.message = acc;
        pending_[pending_n_++] = r;
      }
      if (any_vel) {
        r.message = vel;
        pending_[pending_n_++] = r;
      }
      r.message = fix;
      break;
    }
    default: break;
  }
  if (!ok) return pending_n_ = 0, false;
  for (int c = 0; c < kCols; ++c)
    if (!used[c] && !cell(c).empty())
      return pending_n_ = 0, why = col(c) + ": not used by a " + cell(kKind) + " row; leave it empty", false;
  // Time-ordered per kind; an IMU's samples also strictly increasing (an interval of 0 is no sample).
  const auto k = static_cast<std::size_t>(kind);
  const bool imu = kind == kImu || kind == kImuRate;
  if (seen_kind_[k] && (t < last_time_[k] || (imu && t == last_time_[k])))
    return pending_n_ = 0,
           why = col(kTime) + ": " + std::to_string(t) + (t == last_time_[k] ? " repeats" : " is before") +
                 " the previous " + cell(kKind) + " row's " + std::to_string(last_time_[k]) +
                 " (rows must be time-ordered per kind)", false;
  seen_kind_[k] = true;
  last_time_[k] = t;
  pending_[pending_n_++] = r;
  return true;
}

bool write_sensor_csv_v2_row(std::ostream& out, const SensorRecord& r, const can::GpsAccuracy* acc,
                             const can::GpsVelocity* vel) {
  std::string cells[kCols];
  bool ok = true;
  const auto put = [&](int c, double v) {
    if (!std::isfinite(v)) ok = false;
    cells[c] = cell17(v);
  };
  const auto put3 = [&](int c0, const double* v) {
    for (int i = 0; i < 3; ++i) put(c0 + i, v[i]);
  };
  std::visit([&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<M, can::ImuIncrement>) {
      cells[kKind] = "imu";
      put(kDt, r.dt_s);
      ok = ok && r.dt_s > 0;
      put3(kDthX, m.delta_theta);
      put3(kDvX, m.delta_velocity);
    } else if constexpr (std::is_same_v<M, can::ImuRate>) {
      cells[kKind] = "imu_rate";
      put3(kGyroX, m.rate);
      put3(kAccX, m.specific_force);
    } else if constexpr (std::is_same_v<M, can::AccelerometerVector>) {
      cells[kKind] = "accelerometer";
      put3(kAccX, m.specific_force);
    } else if constexpr (std::is_same_v<M, can::MagnetometerVector>) {
      cells[kKind] = "magnetometer";
      put3(kMagX, m.field);
    } else if constexpr (std::is_same_v<M, can::CompassYaw>) {
      cells[kKind] = "compass";
      put(kYaw, m.yaw);
    } else if constexpr (std::is_same_v<M, can::Inclinometers>) {
      cells[kKind] = "inclinometers";
      put(kRoll, m.roll);
      put(kPitch, m.pitch);
    } else if constexpr (std::is_same_v<M, can::GpsFix>) {
      cells[kKind] = "gps";
      put(kLat, m.latitude / deg);
      put(kLon, m.longitude / deg);
      put(kAlt, m.altitude);
      cells[kQuality] = std::to_string(m.quality);
      cells[kSats] = std::to_string(m.satellites);
      if (acc) {  // 0: not reported, an empty cell
        if (acc->horizontal != 0) put(kHAcc, acc->horizontal);
        if (acc->vertical != 0) put(kVAcc, acc->vertical);
        ok = ok && acc->horizontal >= 0 && acc->vertical >= 0;
      }
      if (vel) {
        put(kVn, vel->velocity_north);
        put(kVe, vel->velocity_east);
        put(kVd, vel->velocity_down);
        put(kVelAcc, vel->accuracy);
        ok = ok && vel->accuracy > 0;
      }
    } else {
      ok = false;
    }
  }, r.message);
  if (!ok) return false;
  cells[kTime] = std::to_string(r.time_us);
  for (int c = 0; c < kCols; ++c) out << (c ? "," : "") << cells[c];
  out << '\n';
  return true;
}

}  // namespace heliest::io

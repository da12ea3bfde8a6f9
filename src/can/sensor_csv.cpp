#include "can/sensor_csv.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include "heliest_support/parse.hpp"  // the one number parser

namespace heliest::io {

namespace sensor_csv_detail {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',') cells.emplace_back();
    else if (c != '\r') cells.back().push_back(c);
  }
  for (auto& s : cells) {  // trim spaces
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return cells;
}

bool blank_or_comment(const std::string& line) {
  return line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos;
}

}  // namespace sensor_csv_detail

namespace {
using sensor_csv_detail::blank_or_comment;
using sensor_csv_detail::split;

enum Col {
  kTime, kKind, kDthX, kDthY, kDthZ, kDvX, kDvY, kDvZ, kYaw, kRoll, kPitch, kLat, kLon, kAlt,
  kQuality, kSats, kCols
};
const char* const kNames[kCols] = {
    "time_tag_s", "kind", "dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad", "dv_x_mps", "dv_y_mps",
    "dv_z_mps", "yaw_rad", "roll_rad", "pitch_rad", "lat_rad", "lon_rad", "alt_m", "fix_quality",
    "satellites"};

std::string cell17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

const char* const kSensorCsvHeader =
    "time_tag_s,kind,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,yaw_rad,"
    "roll_rad,pitch_rad,lat_rad,lon_rad,alt_m,fix_quality,satellites";

bool write_sensor_csv_row(std::ostream& out, const can::AnyMessage& any) {
  std::string cells[kCols];
  bool ok = true;
  std::visit([&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<M, can::ImuIncrement>) {
      cells[kKind] = "imu";
      for (int i = 0; i < 3; ++i) {
        cells[kDthX + i] = cell17(m.delta_theta[i]);
        cells[kDvX + i] = cell17(m.delta_velocity[i]);
      }
    } else if constexpr (std::is_same_v<M, can::CompassYaw>) {
      cells[kKind] = "compass";
      cells[kYaw] = cell17(m.yaw);
    } else if constexpr (std::is_same_v<M, can::Inclinometers>) {
      cells[kKind] = "inclinometers";
      cells[kRoll] = cell17(m.roll);
      cells[kPitch] = cell17(m.pitch);
    } else if constexpr (std::is_same_v<M, can::GpsFix>) {
      cells[kKind] = "gps";
      cells[kLat] = cell17(m.latitude);
      cells[kLon] = cell17(m.longitude);
      cells[kAlt] = cell17(m.altitude);
      cells[kQuality] = std::to_string(m.quality);
      cells[kSats] = std::to_string(m.satellites);
    } else {
      ok = false;
    }
    if constexpr (!std::is_same_v<M, std::monostate>) cells[kTime] = cell17(m.time_tag.seconds());
  }, any);
  if (!ok) return false;
  for (int c = 0; c < kCols; ++c) out << (c ? "," : "") << cells[c];
  out << '\n';
  return true;
}

SensorCsvReader::SensorCsvReader(std::istream& in, std::size_t keep_errors) : in_(in), keep_(keep_errors) {}

void SensorCsvReader::error(const std::string& why) {
  ++malformed_;
  if (errors_.size() < keep_) errors_.push_back({line_, why});
}

bool SensorCsvReader::read_header() {
  if (header_read_) return header_ok_;
  header_read_ = true;
  std::string line;
  bool first = true;
  while (std::getline(in_, line)) {
    ++line_;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first && line.rfind("# heliest-sensor-csv", 0) == 0) {
      first = false;
      if (line != kSensorCsvV2Magic) {
        error("column 1: unsupported version line '" + line.substr(0, 60) + "' (this reader knows version 2, '" +
              kSensorCsvV2Magic + "', and version 1, which has no version line)");
        return false;
      }
      version_ = 2;
      continue;
    }
    first = false;
    if (line[0] == '#') {
      if (version_ == 2) comment_v2(line);
      continue;
    }
    const auto cells = split(line);
    if (version_ == 2) return header_ok_ = header_v2(cells);
    return header_ok_ = header_v1(cells);
  }
  // Not a malformed line (there is none): the input as a whole lacks its header.
  if (errors_.size() < keep_)
    errors_.push_back({line_, line_ == 0 ? "empty input: no header line"
                                         : "no header line in " + std::to_string(line_) + " line(s) of comments and blanks"});
  return false;
}

bool SensorCsvReader::header_v1(const std::vector<std::string>& cells) {
  column_of_.assign(kCols, -1);
  bool v2_names = false;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i] == "time_us") v2_names = true;
    for (int c = 0; c < kCols; ++c)
      if (cells[i] == kNames[c]) column_of_[static_cast<std::size_t>(c)] = static_cast<int>(i);
  }
  if (v2_names && column_of_[kTime] < 0) {
    error(std::string("header has time_us, a version 2 column, but the file does not start with the version line '") +
          kSensorCsvV2Magic + "'");
    return false;
  }
  std::string missing;
  for (int c = 0; c < kCols; ++c)
    if (column_of_[static_cast<std::size_t>(c)] < 0) missing += std::string(missing.empty() ? "" : ", ") + kNames[c];
  if (!missing.empty()) {
    error("header lacks the column(s) " + missing + " (the header is: " + kSensorCsvHeader + ")");
    return false;
  }
  version_ = 1;
  return true;
}

bool SensorCsvReader::parse_row_v1(const std::string& line, can::AnyMessage& out, std::string& why) const {
  const auto cells = split(line);
  auto cell = [&](int c) -> const std::string& {
    static const std::string empty;
    const int i = column_of_[static_cast<std::size_t>(c)];
    return i < static_cast<int>(cells.size()) ? cells[static_cast<std::size_t>(i)] : empty;
  };
  std::vector<bool> used(kCols, false);
  used[kTime] = used[kKind] = true;
  auto number = [&](int c, double& v) {
    used[static_cast<std::size_t>(c)] = true;
    const std::string& s = cell(c);
    if (!heliest_support::parse_finite(s, v)) {
      why = std::string(kNames[c]) + (s.empty() ? " is empty" : " is not a finite number: '" + s + "'");
      return false;
    }
    return true;
  };
  auto count = [&](int c, std::uint16_t& v) {
    double d;
    if (!number(c, d)) return false;
    if (d < 0 || d > 65535 || d != std::floor(d)) {
      why = std::string(kNames[c]) + " must be a whole number 0-65535";
      return false;
    }
    v = static_cast<std::uint16_t>(d);
    return true;
  };
  double t;
  if (!number(kTime, t)) return false;
  const auto tag = can::TimeTag::from_seconds(t);
  if (tag.saturated) return why = "time_tag_s is beyond +-2^20 s", false;
  const std::string& kind = cell(kKind);
  bool ok = true;
  if (kind == "imu") {
    can::ImuIncrement m;
    m.time_tag.raw = tag.raw;
    for (int i = 0; i < 3 && ok; ++i) ok = number(kDthX + i, m.delta_theta[i]) && number(kDvX + i, m.delta_velocity[i]);
    out = m;
  } else if (kind == "compass") {
    can::CompassYaw m;
    m.time_tag.raw = tag.raw;
    ok = number(kYaw, m.yaw);
    out = m;
  } else if (kind == "inclinometers") {
    can::Inclinometers m;
    m.time_tag.raw = tag.raw;
    ok = number(kRoll, m.roll) && number(kPitch, m.pitch);
    out = m;
  } else if (kind == "gps") {
    can::GpsFix m;
    m.time_tag.raw = tag.raw;
    ok = number(kLat, m.latitude) && number(kLon, m.longitude) && number(kAlt, m.altitude) &&
         count(kQuality, m.quality) && count(kSats, m.satellites);
    out = m;
  } else {
    why = "unknown kind '" + kind + "' (imu, compass, inclinometers or gps)";
    return false;
  }
  if (!ok) return false;
  for (int c = 0; c < kCols; ++c)
    if (!used[static_cast<std::size_t>(c)] && !cell(c).empty())
      return why = std::string(kNames[c]) + " is not used by a " + kind + " row; leave it empty", false;
  return true;
}

bool SensorCsvReader::next(SensorRecord& out) {
  if (pending_next_ < pending_n_) {
    out = pending_[pending_next_++];
    return true;
  }
  if (!read_header()) return false;
  std::string line, why;
  while (std::getline(in_, line)) {
    ++line_;
    if (blank_or_comment(line)) continue;
    if (version_ == 1) {
      can::AnyMessage m;
      if (parse_row_v1(line, m, why)) {
        ++rows_;
        out = SensorRecord{};
        out.message = m;
        out.line = line_;
        std::visit([&](const auto& x) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(x)>, std::monostate>) out.time_us = x.time_tag.to_us();
        }, m);
        return true;
      }
    } else if (parse_row_v2(split(line), why)) {
      ++rows_;
      pending_next_ = 1;
      out = pending_[0];
      return true;
    }
    error(why);
  }
  return false;
}

bool SensorCsvReader::next(can::AnyMessage& out) {
  SensorRecord r;
  if (!next(r)) return false;
  out = r.message;
  return true;
}

}  // namespace heliest::io

// Turns a capture (a candump log of C-MIGITS frames, e.g. heliest-sim --capture) into seed inputs
// for each fuzz target, so that fuzzing starts from real traffic rather than from nothing:
//   OUT/candump/      the capture's first lines, and single lines of each message kind
//   OUT/frame_decoder/ the first frames of each CAN identifier, in the target's binary form
//   OUT/sensor_csv/   the decoded samples as sensor CSV, version 1 and version 2 (in Unix time)
//   OUT/estimator/    the decoded samples as estimator records (GPS about the first fix), 1 s and 3 s
// usage: heliest_fuzz_seeds CAPTURE OUT
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <variant>

#include "can/candump_log.hpp"
#include "can/local_frame.hpp"
#include "can/sensor_csv.hpp"
#include "estimator_input.hpp"
#include "heliest/can/codec.hpp"

namespace can = heliest::can;
namespace io = heliest::io;
namespace fs = std::filesystem;

namespace {

bool write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
  return static_cast<bool>(out);
}

std::string frame_bytes(const can::Frame& f) {
  std::string s;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((f.id >> (8 * i)) & 0xFFU));
  s.push_back(static_cast<char>((f.fd ? 1 : 0) | (f.fd_flags << 1)));
  s.append(reinterpret_cast<const char*>(f.data), f.len);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CAPTURE OUT\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read %s\n", argv[0], argv[1]);
    return 1;
  }
  const fs::path out(argv[2]);
  std::error_code ec;
  for (const char* d : {"candump", "frame_decoder", "sensor_csv", "estimator"}) fs::create_directories(out / d, ec);

  io::CandumpReader reader(in);
  io::LogRecord r;
  std::string head, csv = std::string(io::kSensorCsvHeader) + "\n", est_1s, est_3s;
  std::string csv2 = std::string(io::kSensorCsvV2Magic) + "\n" + io::kSensorCsvV2Header + "\n";
  heliest::TimeUs last_imu_us = -1;
  std::map<std::uint32_t, int> per_id;
  std::optional<io::LocalFrame> frame;
  std::uint64_t last_us = 0;
  std::size_t n = 0;
  double t0 = -1;
  while (reader.next(r)) {
    const std::string line = io::format_candump_line(r);
    if (n++ < 400) head += line + "\n";
    int& k = per_id[r.frame.id];
    if (k < 3) {
      write_file(out / "frame_decoder" / ("id" + std::to_string(r.frame.id) + "-" + std::to_string(k)), frame_bytes(r.frame));
      if (k == 0) write_file(out / "candump" / ("line-id" + std::to_string(r.frame.id)), line + "\n");
      ++k;
    }
    const can::Decoded d = can::decode_any(r.frame);
    if (d.error != can::DecodeError::kOk) continue;
    std::ostringstream row;
    if (io::write_sensor_csv_row(row, d.message) && n < 1500) {
      csv += row.str();
      // Version 2: the same samples in Unix time (2024), increments with their intervals.
      io::SensorRecord rec2;
      rec2.message = d.message;
      std::visit([&](const auto& m) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) rec2.time_us = m.time_tag.to_us();
      }, d.message);
      if (std::holds_alternative<can::ImuIncrement>(d.message)) {
        rec2.dt_s = last_imu_us < 0 ? 0.01 : heliest::seconds<double>(rec2.time_us - last_imu_us);
        last_imu_us = rec2.time_us;
      }
      rec2.time_us += 1710773351206000;
      std::ostringstream row2;
      if (rec2.dt_s >= 0 && io::write_sensor_csv_v2_row(row2, rec2)) csv2 += row2.str();
    }

    heliest_fuzz::Record rec;
    double t = -1;
    if (const auto* m = std::get_if<can::ImuIncrement>(&d.message)) {
      rec.kind = heliest_fuzz::kImu;
      t = m->time_tag.seconds();
      rec.field[0] = 0.01f;
      for (int i = 0; i < 3; ++i) {
        rec.field[1 + i] = static_cast<float>(m->delta_theta[i]);
        rec.field[4 + i] = static_cast<float>(m->delta_velocity[i]);
      }
    } else if (const auto* m = std::get_if<can::Inclinometers>(&d.message)) {
      rec.kind = heliest_fuzz::kInclinometer;
      t = m->time_tag.seconds();
      rec.field[0] = static_cast<float>(m->roll);
      rec.field[1] = static_cast<float>(m->pitch);
    } else if (const auto* m = std::get_if<can::CompassYaw>(&d.message)) {
      rec.kind = heliest_fuzz::kCompass;
      t = m->time_tag.seconds();
      rec.field[0] = static_cast<float>(m->yaw);
    } else if (const auto* m = std::get_if<can::GpsFix>(&d.message)) {
      rec.kind = heliest_fuzz::kGps;
      t = m->time_tag.seconds();
      const io::Geodetic g{m->latitude, m->longitude, m->altitude};
      if (!frame) frame.emplace(g);
      const io::Ned ned = frame->to_ned(g);
      rec.field[0] = static_cast<float>(ned.north);
      rec.field[1] = static_cast<float>(ned.east);
      rec.field[2] = static_cast<float>(ned.down);
      rec.field[3] = 0.0f;
    } else {
      continue;
    }
    if (t0 < 0) t0 = t;
    const auto t_us = static_cast<std::uint64_t>((t - t0) * 1e6 + 0.5) + 1000000;
    rec.dt_us = static_cast<std::int32_t>(t_us - last_us);
    last_us = t_us;
    if (t - t0 < 1.0) heliest_fuzz::append_record(est_1s, rec);
    if (t - t0 < 3.0) heliest_fuzz::append_record(est_3s, rec);
  }
  const bool ok = write_file(out / "candump" / "capture-head.log", head) &&
                  write_file(out / "sensor_csv" / "capture.csv", csv) &&
                  write_file(out / "sensor_csv" / "capture-v2.csv", csv2) &&
                  write_file(out / "estimator" / "capture-1s.bin", est_1s) &&
                  write_file(out / "estimator" / "capture-3s.bin", est_3s);
  if (!ok || n == 0) {
    std::fprintf(stderr, "%s: %s\n", argv[0], n == 0 ? "the capture holds no frames" : "cannot write the seeds");
    return 1;
  }
  std::printf("%zu frames -> seeds in %s\n", n, argv[2]);
  return 0;
}

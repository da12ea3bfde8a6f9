// Throughput of the CAN paths: decoding frames from memory and parsing candump log lines.
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "heliest/can/codec.hpp"
#include "heliest_support/rng.hpp"

namespace {

using namespace heliest;

// A capture-like mix: 100 Hz increments dominate, the other sensors and the status are rarer.
std::vector<can::Frame> frame_mix(std::size_t n) {
  heliest_support::Rng rng(1);
  const auto u = [&](heliest_support::Rng& g) { return g.uniform(-1, 1); };
  std::vector<can::Frame> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const can::TimeTag tt{static_cast<std::int64_t>(i) << 36};
    switch (i % 20) {
      case 5: { can::CompassYaw m; m.time_tag = tt; m.yaw = u(rng); can::encode(m, out[i]); break; }
      case 10: { can::Inclinometers m; m.time_tag = tt; m.roll = u(rng); can::encode(m, out[i]); break; }
      case 15: { can::GpsFix m; m.time_tag = tt; m.latitude = u(rng); can::encode(m, out[i]); break; }
      case 19: { can::SystemStatus m; m.time_tag = tt; can::encode(m, out[i]); break; }
      default: {
        can::ImuIncrement m;
        m.time_tag = tt;
        for (auto& v : m.delta_theta) v = 0.01 * u(rng);
        for (auto& v : m.delta_velocity) v = 0.1 * u(rng);
        can::encode(m, out[i]);
      }
    }
  }
  return out;
}

void BM_DecodeAnyMixedFrames(benchmark::State& state) {
  const auto frames = frame_mix(4096);
  can::ErrorCounts counts;
  std::size_t i = 0;
  for (auto _ : state) {
    can::Decoded d = can::decode_counted(frames[i++ & 4095], counts);
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  if (counts.rejected() != 0) state.SkipWithError("a frame was rejected");
}
BENCHMARK(BM_DecodeAnyMixedFrames);

void BM_DecodeImuIncrement(benchmark::State& state) {
  std::vector<can::Frame> frames;
  for (const auto& f : frame_mix(4096))
    if (f.id == can::kCanIdImuIncrement) frames.push_back(f);
  std::size_t i = 0;
  can::ImuIncrement m;
  for (auto _ : state) {
    const can::DecodeError e = can::decode(frames[i++ % frames.size()], m);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(m);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_DecodeImuIncrement);

void BM_EncodeImuIncrement(benchmark::State& state) {
  can::ImuIncrement m;
  m.delta_theta[0] = 0.001;
  m.delta_velocity[2] = -0.0981;
  can::Frame f;
  for (auto _ : state) {
    ++m.time_tag.raw;
    const can::EncodeStatus s = can::encode(m, f);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(f);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_EncodeImuIncrement);

std::vector<std::string> log_lines(std::size_t n) {
  std::vector<std::string> lines;
  io::LogRecord r;
  r.interface = "vcan0";
  const auto frames = frame_mix(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.seconds = 1700000000 + static_cast<std::int64_t>(i / 100);
    r.nanoseconds = static_cast<std::uint32_t>((i % 100) * 10000000);
    r.frame = frames[i];
    lines.push_back(io::format_candump_line(r));
  }
  return lines;
}

void BM_ParseCandumpLine(benchmark::State& state) {
  const auto lines = log_lines(4096);
  io::LogRecord r;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto k = io::parse_candump_line(lines[i++ & 4095], r);
    benchmark::DoNotOptimize(k);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ParseCandumpLine);

// The whole reader over an in-memory log: getline, parse, and the decode of each frame.
void BM_ReadAndDecodeLog(benchmark::State& state) {
  std::string text;
  for (const auto& l : log_lines(20000)) text += l + '\n';
  std::int64_t lines = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    io::CandumpReader reader(in);
    io::LogRecord r;
    can::ErrorCounts counts;
    while (reader.next(r)) benchmark::DoNotOptimize(can::decode_counted(r.frame, counts));
    lines += static_cast<std::int64_t>(reader.lines());
  }
  state.SetItemsProcessed(lines);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ReadAndDecodeLog)->Unit(benchmark::kMillisecond);

void BM_FormatCandumpLine(benchmark::State& state) {
  const auto frames = frame_mix(4096);
  io::LogRecord r;
  r.interface = "vcan0";
  std::size_t i = 0;
  for (auto _ : state) {
    r.frame = frames[i++ & 4095];
    std::string s = io::format_candump_line(r);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FormatCandumpLine);

}  // namespace

BENCHMARK_MAIN();

// heliest-soak: the whole input path for many simulated hours, as fast as the machine goes. The
// simulator flies the A109 (truth feedback) round the guidance's square of hover and cruise legs; every sensor sample is written as a C-MIGITS-style
// frame into a candump line (heliest-sim --capture's encoder) on an in-memory bus, and the bus is
// read by the very code heliest-run runs: io::open_capture_stream (the capture source: candump
// parsing, decoding, time-tag checks) and io::EstimatorLoop (message -> sample, Estimator step,
// estimate CSV with --csv). Optionally lines are dropped or corrupted on the way (a lossy bus).
//
// Checked, with a non-zero exit and a message naming what failed:
// - counters: lines written = lines read + dropped; lines read = records + malformed; records =
//   decoded + rejected (frames the source read); for each sensor, samples pushed = the outcomes the Estimator counts (plus
//   at most a ring's worth still queued);
// - errors bounded: in every hour (--window) after the first, the filter's attitude, position and velocity
//   errors stay within 5 sigma of its own covariance in all but 1 % of the checks, except while the
//   Estimator reports a sensor isolated (then it coasts, and says so); and in every window attitude
//   errors stay under 2 deg and position errors under 100 m, isolations included;
// - memory flat: resident size after the first window grows by no more than 1 MiB.
// The summary is printed and, with --json, written for tools/make-report (docs/results.md).
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "io/cli.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "can/local_frame.hpp"
#include "can/message_source.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/estimator/estimator.hpp"
#include "io/estimate_csv.hpp"
#include "io/estimator_loop.hpp"
#include "heliest_sim/capture.hpp"
#include "heliest_sim/estimator_observer.hpp"
#include "heliest_support/rng.hpp"
#include "heliest_sim/scenario.hpp"
#include "heliest_sim/trim.hpp"

namespace can = heliest::can;
namespace io = heliest::io;
namespace hs = heliest_sim;

namespace {

constexpr double kRadToDeg = 1.0 / heliest::deg;
const double kOriginDeg[3] = {34.0205, -118.2856, 60.0};

// Hard bounds on the filter's errors in any window, isolations included (deg, m): an order of
// magnitude above the paper's noise figures, far below what coasting without aiding reaches.
constexpr double kMaxAttitudeErrorDeg = 2.0;
constexpr double kMaxPositionError = 100.0;

// AddressSanitizer keeps freed memory in quarantine, so resident size grows under it by design:
// the memory check holds in ordinary builds only (the figures are printed either way).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kMemoryChecked = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kMemoryChecked = false;
#else
constexpr bool kMemoryChecked = true;
#endif
#else
constexpr bool kMemoryChecked = true;
#endif

long resident_kib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// The lossy bus draws from its own stream of the simulator's RNG, so that loss does not disturb
// the sensor noise.
constexpr std::uint64_t kLossStream = 0x105E;

struct Hour {
  double att_sq = 0, pos_sq = 0, vel_sq = 0;  // sums of squared errors (deg^2, m^2, (m/s)^2)
  double att_max = 0, pos_max = 0, vel_max = 0;
  double dr_pos = 0, dr_att = 0;  // dead reckoning's error at the end of the hour (m, deg)
  long checks = 0, outside = 0;   // per-axis checks against 5 sigma, and how many failed
  long isolated = 0;              // log instants with a sensor isolated (failed): not checked
  double isolated_pos_max = 0;    // the worst position error while one was (m)
  long n = 0;
  long rss_kib = 0;
};

struct Options {
  double hours = 24;
  std::uint64_t seed = 1;
  double drop = 0, corrupt = 0;
  double window = 3600;  // s: the statistics' window ("hour" in the output)
  std::string json, csv, capture;
};

// 0: parsed; otherwise the exit status (0 after --help).
int parse(int argc, char** argv, Options& o) {
  CLI::App app{"heliest-soak: a long accelerated flight through capture, decoding and estimation"};
  app.name("heliest-soak");
  app.add_option("--hours", o.hours, "simulated hours")->capture_default_str()->check(io::positive());
  app.add_option("--seed", o.seed, "random seed")->capture_default_str();
  const CLI::Validator probability = io::number_in(0, std::nextafter(1.0, 0.0), false, "must be in [0, 1)");
  app.add_option("--drop-rate", o.drop, "probability that a line is lost")->check(probability);
  app.add_option("--corrupt-rate", o.corrupt, "probability that a line has a bit flipped")
      ->check(probability);
  app.add_option("--window", o.window, "statistics window, s (the \"hour\")")->capture_default_str()
      ->check(io::number_in(60, HUGE_VAL, false, "must be >= 60 s"));
  app.add_option("--json", o.json, "write the summary for tools/make-report");
  app.add_option("--csv", o.csv, "write every estimate (the estimate CSV schema; large)");
  app.add_option("--capture", o.capture, "write the lines that crossed the lossy bus, a candump capture (large)");
  if (const auto exit_status = io::parse_command_line(app, argc, argv)) return *exit_status == 0 ? -1 : *exit_status;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (const int rc = parse(argc, argv, opt); rc != 0) return rc < 0 ? 0 : rc;

  const hs::Model model(hs::a109());
  hs::ScenarioConfig sc;
  sc.duration = opt.hours * 3600.0;
  sc.seed = opt.seed;
  // Hover and cruise legs round a square, again and again (heliest-sim --guidance legs): the
  // attitude loop alone would drift off for ever under any tilt away from trim.
  sc.guidance.enabled = true;
  sc.log_rate = 1.0;
  sc.feedback = hs::FeedbackSource::kTruth;
  if (const std::string why = hs::validate(sc); !why.empty()) {
    std::cerr << "heliest-soak: " << why << "\n";
    return 2;
  }

  std::stringstream wire, bus;  // the recorder's lines; the lines that survive the lossy bus
  hs::CaptureRecorder recorder(wire, "can0", kOriginDeg);
  heliest::Estimator<double> est(hs::estimator_config(sc.sensors));
  std::ofstream csv;
  if (!opt.csv.empty()) {
    csv.open(opt.csv);
    csv << io::estimate_csv_header();
  }
  std::ofstream capture;
  if (!opt.capture.empty()) capture.open(opt.capture);
  // heliest-run's path: the capture source over the in-memory bus, then the loop.
  const std::unique_ptr<io::MessageSource> source = io::open_capture_stream(bus);
  io::EstimatorLoop<heliest::Estimator<double>> loop(
      est, io::Geodetic{kOriginDeg[0] * heliest::deg, kOriginDeg[1] * heliest::deg, kOriginDeg[2]},
      opt.csv.empty() ? nullptr : &csv);
  heliest_support::Rng loss(opt.seed, kLossStream);
  std::uint64_t dropped = 0, corrupted = 0;
  std::string line;

  hs::ScenarioRunner runner(model, sc);
  runner.on_sample([&](const hs::SensorSample& sample) {
    recorder.add(sample);
    while (std::getline(wire, line)) {
      if (opt.drop > 0 && loss.uniform() < opt.drop) {
        ++dropped;
        continue;
      }
      if (opt.corrupt > 0 && loss.uniform() < opt.corrupt && line.size() > 40) {
        // One bit of one hex digit of the payload (after "(seconds) can0 100##1"): the line then
        // either no longer parses or fails a checksum, unless the bit lies in the frame's padding.
        line[31 + static_cast<std::size_t>(loss.uniform() * static_cast<double>(line.size() - 32))] ^= 0x01;
        ++corrupted;
      }
      bus << line << '\n';
      if (capture.is_open()) capture << line << '\n';
    }
    wire.clear();
    wire.str(std::string());
    io::Sample s;
    while (source->next(s) == io::SourceStatus::kSample) loop.feed(s);
    bus.clear();  // at its end for now: the next sample's lines follow
    bus.str(std::string());
  });

  std::vector<Hour> hours(static_cast<std::size_t>(std::ceil(sc.duration / opt.window)));
  runner.on_record([&](const hs::StepRecord& rec) {
    const heliest::Estimate<double>& e = est.estimate();
    if (e.mode != heliest::EstimatorMode::navigating || rec.t < 60.0) return;  // after alignment
    const auto h = std::min(hours.size() - 1, static_cast<std::size_t>(rec.t / opt.window));
    Hour& H = hours[h];
    const heliest::Quaternion<double> q_true = hs::jpl_quaternion(rec.truth.q_nb);
    const double att = e.attitude.angle_to(q_true) * kRadToDeg;
    const Eigen::Vector3d dp = e.position - rec.truth.p_n, dv = e.velocity - rec.v_n;
    H.att_sq += att * att;
    H.pos_sq += dp.squaredNorm();
    H.vel_sq += dv.squaredNorm();
    H.att_max = std::max(H.att_max, att);
    H.pos_max = std::max(H.pos_max, dp.norm());
    H.vel_max = std::max(H.vel_max, dv.norm());
    const Eigen::Vector3d dtheta = e.attitude.small_angle_from(q_true);
    // While the Estimator has a sensor isolated it coasts on the others and says so (health
    // flags): its covariance is then no claim to check. Counted, and bounded below.
    if (e.inclinometer.failed || e.compass.failed || e.gps.failed) {
      ++H.isolated;
      H.isolated_pos_max = std::max(H.isolated_pos_max, dp.norm());
    } else {
      for (int i = 0; i < 3; ++i) {
        H.outside += std::abs(dtheta[i]) > 5 * std::sqrt(e.attitude_variance[i]);
        H.outside += std::abs(dp[i]) > 5 * std::sqrt(e.translation_variance[i]);
        H.outside += std::abs(dv[i]) > 5 * std::sqrt(e.translation_variance[3 + i]);
      }
      H.checks += 9;
    }
    ++H.n;
    H.dr_pos = (e.dr_position - rec.truth.p_n).norm();
    H.dr_att = e.dr_attitude.angle_to(q_true) * kRadToDeg;
    H.rss_kib = resident_kib();
  });

  const auto wall0 = std::chrono::steady_clock::now();
  const hs::RunSummary sum = runner.run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const heliest::Estimate<double>& e = est.estimate();

  std::vector<std::string> failures;
  if (!sum.ok) failures.push_back("the simulation stopped: " + sum.message);
  const io::SourceStats& ss = source->stats();
  const can::ErrorCounts& decode = ss.decode;
  const std::uint64_t lines_read = ss.lines, malformed = ss.malformed_lines, records = ss.frames_read;
  const std::uint64_t time_rejected = ss.time.backwards + ss.time.repeated;
  const io::InputCounts& in = loop.input().counts();
  const std::uint64_t pushed[4] = {in.imu, in.inclinometer, in.compass, in.gps};
  const std::uint64_t written = recorder.frames();
  if (written != lines_read + dropped)
    failures.push_back("lines written " + std::to_string(written) + " != read " + std::to_string(lines_read) +
                       " + dropped " + std::to_string(dropped));
  if (lines_read != records + malformed) failures.push_back("lines read != records + malformed");
  if (records != decode.decoded() + decode.rejected() + ss.foreign_frames + ss.error_frames.frames)
    failures.push_back("records != decoded + rejected");
  if (decode.decoded() != ss.time.accepted + time_rejected)
    failures.push_back("decoded != time tags accepted + rejected");
  if (ss.time.accepted != in.imu + in.inclinometer + in.compass + in.gps + in.no_fix + in.not_inputs + loop.before_zero())
    failures.push_back("time tags accepted != samples pushed + not pushed");
  const heliest::SensorStatus* st[4] = {&e.imu, &e.inclinometer, &e.compass, &e.gps};
  const char* names[4] = {"imu", "inclinometers", "compass", "gps"};
  for (int i = 0; i < 4; ++i) {
    const heliest::SensorStatus& s = *st[i];
    const std::uint64_t outcomes = std::uint64_t{s.dropped} + s.fused + s.gated + s.invalid + s.stale +
                                   s.out_of_order + s.unused + s.saturated + s.isolated + s.stuck + s.averaged;
    // received counts what step() took from the rings: the last few pushed may still be queued.
    if (s.received > pushed[i] || pushed[i] - s.received > 16 || outcomes > s.received || s.received - outcomes > 16)
      failures.push_back(std::string(names[i]) + ": pushed " + std::to_string(pushed[i]) + ", received " +
                         std::to_string(s.received) + ", outcomes " + std::to_string(outcomes));
  }
  for (std::size_t h = 1; h < hours.size(); ++h) {
    const Hour& H = hours[h];
    if (H.n == 0) continue;
    if (H.att_max > kMaxAttitudeErrorDeg || H.pos_max > kMaxPositionError)
      failures.push_back("window " + std::to_string(h + 1) + ": errors not bounded: attitude " +
                         std::to_string(H.att_max) + " deg, position " + std::to_string(H.pos_max) + " m");
    if (H.outside > H.checks / 100)
      failures.push_back("window " + std::to_string(h + 1) + ": " + std::to_string(H.outside) + " of " +
                         std::to_string(H.checks) + " error components beyond 5 sigma");
    if (kMemoryChecked && H.rss_kib - hours[0].rss_kib > 1024)
      failures.push_back("window " + std::to_string(h + 1) + ": resident memory grew by " +
                         std::to_string(H.rss_kib - hours[0].rss_kib) + " KiB since the first");
  }

  std::ostringstream js;
  js << "{\n  \"hours\": " << opt.hours << ", \"seed\": " << opt.seed << ", \"drop_rate\": " << opt.drop
     << ", \"corrupt_rate\": " << opt.corrupt << ", \"window_s\": " << opt.window << ", \"memory_checked\": " << (kMemoryChecked ? "true" : "false") << ",\n  \"wall_s\": " << wall << ", \"real_time_factor\": "
     << sc.duration / wall << ",\n  \"lines_written\": " << written << ", \"lines_dropped\": " << dropped
     << ", \"lines_corrupted\": " << corrupted << ", \"lines_read\": " << lines_read << ", \"malformed\": "
     << malformed << ", \"records\": " << records << ", \"decoded\": " << decode.decoded() << ", \"rejected\": "
     << decode.rejected() << ", \"time_tag_rejected\": " << time_rejected << ", \"increments_lost\": "
     << ss.time.missing_increments << ",\n  \"estimator\": {\"steps\": " << e.steps << ", \"imu_gaps\": "
     << e.imu_gaps << ", \"reinitialisations\": " << e.reinitialisations << ", \"flags_now\": " << e.flags_now << ", \"flags_latched\": " << e.flags_latched;
  for (int i = 0; i < 4; ++i)
    js << ", \"" << names[i] << "\": {\"received\": " << st[i]->received << ", \"fused\": " << st[i]->fused
       << ", \"gated\": " << st[i]->gated << ", \"invalid\": " << st[i]->invalid << ", \"isolated\": "
       << st[i]->isolated << ", \"failures\": " << st[i]->failures << ", \"recoveries\": " << st[i]->recoveries
       << "}";
  js << "},\n  \"per_hour\": [";
  for (std::size_t h = 0; h < hours.size(); ++h) {
    const Hour& H = hours[h];
    const double n = H.n ? static_cast<double>(H.n) : 1.0;
    js << (h ? ",\n    " : "\n    ") << "{\"hour\": " << h + 1 << ", \"att_rms_deg\": " << std::sqrt(H.att_sq / n)
       << ", \"att_max_deg\": " << H.att_max << ", \"pos_rms_m\": " << std::sqrt(H.pos_sq / n) << ", \"pos_max_m\": "
       << H.pos_max << ", \"vel_rms_mps\": " << std::sqrt(H.vel_sq / n) << ", \"vel_max_mps\": " << H.vel_max
       << ", \"beyond_5_sigma\": " << H.outside << ", \"checks\": " << H.checks << ", \"isolated_s\": "
       << H.isolated / sc.log_rate << ", \"isolated_pos_max_m\": " << H.isolated_pos_max << ", \"dr_pos_m\": " << H.dr_pos
       << ", \"dr_att_deg\": " << H.dr_att << ", \"rss_kib\": " << H.rss_kib << "}";
  }
  js << "\n  ],\n  \"passed\": " << (failures.empty() ? "true" : "false") << ",\n  \"failures\": [";
  for (std::size_t i = 0; i < failures.size(); ++i) js << (i ? ", " : "") << "\"" << failures[i] << "\"";
  js << "]\n}\n";

  std::printf("heliest-soak: %.1f simulated h in %.1f s (real-time factor %.0f), seed %llu\n", opt.hours, wall,
              sc.duration / wall, static_cast<unsigned long long>(opt.seed));
  std::printf("  frames %llu written, %llu dropped, %llu corrupted; %llu decoded, %llu rejected, %llu malformed lines\n",
              static_cast<unsigned long long>(written), static_cast<unsigned long long>(dropped),
              static_cast<unsigned long long>(corrupted), static_cast<unsigned long long>(decode.decoded()),
              static_cast<unsigned long long>(decode.rejected()), static_cast<unsigned long long>(malformed));
  std::printf("  %-5s %9s %9s %9s %9s %9s %9s %10s %9s\n", "hour", "att rms", "att max", "pos rms", "pos max",
              "vel rms", "DR pos", "DR att", "RSS KiB");
  for (std::size_t h = 0; h < hours.size(); ++h) {
    const Hour& H = hours[h];
    const double n = H.n ? static_cast<double>(H.n) : 1.0;
    std::printf("  %-5zu %8.4f° %8.4f° %8.4fm %8.4fm %7.4fm/s %8.1fm %9.2f° %9ld\n", h + 1, std::sqrt(H.att_sq / n),
                H.att_max, std::sqrt(H.pos_sq / n), H.pos_max, std::sqrt(H.vel_sq / n), H.dr_pos, H.dr_att, H.rss_kib);
  }
  if (!opt.json.empty()) {
    std::ofstream out(opt.json);
    out << js.str();
    if (!out) {
      std::cerr << "heliest-soak: cannot write " << opt.json << "\n";
      return 1;
    }
  }
  for (const std::string& f : failures) std::cerr << "heliest-soak: FAILED: " << f << "\n";
  return failures.empty() ? 0 : 1;
}

#pragma once
// Writes typed messages as a candump capture stamped with a simulation clock: what a simulator's
// --capture option needs. canplayer replays the capture with the same spacing in time.
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>

#include "can/candump_log.hpp"
#include "heliest/can/codec.hpp"

namespace heliest::io {

class CaptureWriter {
 public:
  // Simulation time t is written as epoch_ns + t (candump needs absolute, non-negative times).
  explicit CaptureWriter(std::ostream& out, std::string interface = "can0",
                         std::int64_t epoch_ns = 1700000000LL * 1000000000, int digits = 6)
      : writer_(out, digits), interface_(std::move(interface)), epoch_ns_(epoch_ns) {}

  // Encodes m and writes it at simulation time t seconds. A message with a NaN or infinite field
  // is not written (counted in refused()); a saturated one is written and counted.
  template <class M>
  can::EncodeStatus add(double t, const M& m, std::uint16_t flags = can::kFlagReady) {
    can::Frame f;
    const can::EncodeStatus s = can::encode(m, f, flags);
    if (s == can::EncodeStatus::kNotFinite || !std::isfinite(t) || t < -epoch_ns_ * 1e-9) {
      ++refused_;
      return can::EncodeStatus::kNotFinite;
    }
    if (s == can::EncodeStatus::kSaturated) ++saturated_;
    writer_.write(epoch_ns_ + std::llround(t * 1e9), interface_, f);
    ++frames_;
    return s;
  }

  std::uint64_t frames() const { return frames_; }
  std::uint64_t saturated() const { return saturated_; }
  std::uint64_t refused() const { return refused_; }

 private:
  CandumpWriter writer_;
  std::string interface_;
  std::int64_t epoch_ns_;
  std::uint64_t frames_ = 0, saturated_ = 0, refused_ = 0;
};

}  // namespace heliest::io

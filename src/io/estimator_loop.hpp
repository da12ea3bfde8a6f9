#pragma once
// The deployed path from a message source to the outputs, one for every program (heliest-run on a
// capture, a sensor CSV or a live interface; heliest-soak on its in-memory bus): each Sample (already
// decoded and time-tag checked by its MessageSource) -> EstimatorInput (message -> sample) ->
// Estimator; on each 3502 increment one step of the fixed-rate loop, then the outputs: the estimate
// CSV row and, at publish_rate_hz on the IMU's own time stamps (any IMU rate), a 3501.
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "can/message_source.hpp"
#include "can/socketcan.hpp"
#include "heliest/can/codec.hpp"
#include "heliest/common/time.hpp"
#include "io/estimate_csv.hpp"
#include "io/estimator_input.hpp"
#include "io/nav_solution.hpp"

namespace heliest::io {

struct PublishCounts {
  std::uint64_t published = 0, failures = 0, saturated = 0;
  std::string last_error;
};

template <class Est>
class EstimatorLoop {
 public:
  using Send = std::function<Status(const can::Frame&, TimeUs estimate_time)>;

  // csv: where estimate rows go (nullptr: none; the header is the caller's, estimate_csv_header()).
  // send: publishes a 3501 frame (empty: no 3501), at publish_rate_hz while navigating.
  // frames: the sensors' rotations and the magnetometer's calibration (settings' [imu], [magnetometer]).
  EstimatorLoop(Est& est, std::optional<Geodetic> origin, std::ostream* csv = nullptr, Send send = {},
                double publish_rate_hz = 10, const SensorFrames& frames = {})
      : est_(est), input_(origin, frames), csv_(csv), send_(std::move(send)),
        publish_period_us_(publish_rate_hz > 0 ? std::max<TimeUs>(1, from_seconds(1.0 / publish_rate_hz)) : 0) {}

  // One sample from a MessageSource. Returns what it was.
  InputKind feed(const Sample& s) {
    if (s.time_us < 0) {  // before the sensors' clock started: no sample time for it
      ++before_zero_;
      return InputKind::kNotInput;
    }
    const InputKind kind = input_.push(est_, s.message, s.time_us, s.dt_s);
    if (!have_time_ || s.time_us > latest_us_) latest_us_ = s.time_us, have_time_ = true;
    if (kind == InputKind::kImu) {
      // The loop's step for heliest-run and heliest-soak: one per increment, at the latest time
      // tag received (the sensor unit's clock: the time it is now, as far as the frames tell).
      const auto& e = est_.step(latest_us_);
      if (csv_) *csv_ << estimate_csv_row(e);
      if (send_) publish(e);
    }
    return kind;
  }

  // A turn with nothing to read (a live source's poll timed out): the loop still runs on the clock,
  // at the latest time tag plus the host time since it arrived, so that a silent sensor, the IMU
  // included, is reported timed out (Estimator::step(now)). Nothing before the first sample.
  void idle(TimeUs since_latest_us) {
    if (have_time_) est_.step(latest_us_ + since_latest_us);
  }

  const EstimatorInput& input() const { return input_; }
  const PublishCounts& publish_counts() const { return publish_; }
  std::uint64_t before_zero() const { return before_zero_; }

 private:
  // A 3501 each time the estimate's time enters a new publish period (t / period), so that the rate
  // follows the time stamps, whatever the IMU's rate.
  template <class E>
  void publish(const E& e) {
    const auto t = static_cast<TimeUs>(e.time_us);
    if (publish_period_us_ <= 0) return;
    const TimeUs slot = t / publish_period_us_;
    if (have_slot_ && slot == last_slot_) return;
    have_slot_ = true;
    last_slot_ = slot;
    if (!input_.frame() || e.mode != EstimatorMode::navigating) return;
    can::Frame f;
    const can::EncodeStatus es = can::encode(nav_solution(e, *input_.frame()), f);
    if (es == can::EncodeStatus::kSaturated) ++publish_.saturated;
    const Status ps = es == can::EncodeStatus::kNotFinite ? Status{false, 0, "estimate is not finite"} : send_(f, t);
    if (ps.ok) {
      ++publish_.published;
    } else {
      ++publish_.failures;
      publish_.last_error = ps.message;
    }
  }

  Est& est_;
  EstimatorInput input_;
  std::ostream* csv_;
  Send send_;
  TimeUs publish_period_us_;
  TimeUs last_slot_ = 0;
  bool have_slot_ = false;
  PublishCounts publish_;
  std::uint64_t before_zero_ = 0;
  TimeUs latest_us_ = 0;
  bool have_time_ = false;
};

}  // namespace heliest::io

#pragma once
// Checks message time tags as a stream arrives: a tag going backwards or repeating is rejected, a
// gap in the 3502 increments is counted with the number of increments lost, and the weekly rollover
// of GPS time of week is unwrapped so that time keeps increasing. All in integer microseconds
// (heliest::TimeUs) from the decoded tag onward: TimeTag::to_us, then integer arithmetic only.
#include <array>
#include <cstdint>
#include <variant>

#include "heliest/can/codec.hpp"
#include "heliest/common/time.hpp"

namespace heliest::can {

enum class TimeCheck : std::uint8_t {
  kOk,         // accepted
  kGap,        // accepted, but increments are missing before it (counted in missing_increments)
  kBackwards,  // rejected: earlier than the previous message of the same kind
  kRepeated,   // rejected: the same tag as the previous message of the same kind (a duplicate)
};

struct TimeTagStats {
  std::uint64_t accepted = 0;
  std::uint64_t backwards = 0;
  std::uint64_t repeated = 0;
  std::uint64_t gaps = 0;
  std::uint64_t missing_increments = 0;  // 3502 intervals lost in those gaps
  std::uint64_t week_rollovers = 0;
};

class TimeTagMonitor {
 public:
  static constexpr TimeUs kWeek = 604800 * us_per_second;  // GPS time of week starts again at 0
  static constexpr TimeUs kHour = 3600 * us_per_second;

  // increment_period_us: the 3502 output interval (10000 us at 100 Hz). 0 (the default): learnt
  // from the stream as the shortest interval between accepted increments, so that any IMU rate
  // works; no gap is counted before two increments have set it.
  explicit constexpr TimeTagMonitor(TimeUs increment_period_us = 0) : period_us_(increment_period_us) {}

  // Checks message m (one of AnyMessage's types); *time_us receives its unwrapped time tag.
  template <class M>
  TimeCheck check(const M& m, TimeUs* time_us = nullptr) {
    return check_kind(index_of<M>(), std::is_same_v<M, ImuIncrement> || std::is_same_v<M, ImuRate>, m.time_tag, time_us);
  }
  TimeCheck check(const AnyMessage& any, TimeUs* time_us = nullptr) {
    return std::visit([&](const auto& m) {
      if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) return TimeCheck::kBackwards;
      else return check(m, time_us);
    }, any);
  }

  const TimeTagStats& stats() const { return stats_; }
  // The 3502 interval in use (given or learnt); 0 while unknown.
  TimeUs increment_period_us() const { return period_us_; }

 private:
  template <class M>
  static constexpr std::size_t index_of() {
    return AnyMessage(M{}).index();
  }

  TimeCheck check_kind(std::size_t kind, bool increments, TimeTag tag, TimeUs* time_us) {
    Last& last = last_[kind];
    const TimeUs tow = tag.to_us();
    TimeUs t = tow + last.week_offset;
    // Late in the week and now early in it: the time of week rolled over, not time going back.
    if (last.seen && last.t - last.week_offset > kWeek - kHour && tow < kHour) {
      last.week_offset += kWeek;
      t += kWeek;
      ++stats_.week_rollovers;
    }
    if (last.seen && t < last.t) return ++stats_.backwards, TimeCheck::kBackwards;
    if (last.seen && t == last.t) return ++stats_.repeated, TimeCheck::kRepeated;
    TimeCheck result = TimeCheck::kOk;
    if (increments && last.seen) {
      const TimeUs dt = t - last.t;
      if (learning_ && (period_us_ == 0 || dt < period_us_)) period_us_ = dt;
      // More than 1.5 intervals: round(dt / period) - 1 increments are missing.
      if (period_us_ > 0 && 2 * dt > 3 * period_us_) {
        ++stats_.gaps;
        stats_.missing_increments += static_cast<std::uint64_t>((dt + period_us_ / 2) / period_us_ - 1);
        result = TimeCheck::kGap;
      }
    }
    last.t = t;
    last.seen = true;
    ++stats_.accepted;
    if (time_us) *time_us = t;
    return result;
  }

  struct Last {
    TimeUs t = 0;
    TimeUs week_offset = 0;
    bool seen = false;
  };
  TimeUs period_us_;
  bool learning_ = period_us_ == 0;
  std::array<Last, std::variant_size_v<AnyMessage>> last_{};
  TimeTagStats stats_;
};

}  // namespace heliest::can

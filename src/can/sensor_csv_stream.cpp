#include "can/sensor_csv_stream.hpp"

#include <ostream>

namespace heliest::io {

SensorCsvV2Stream::SensorCsvV2Stream(std::ostream& out) : out_(out) {
  out_ << kSensorCsvV2Magic << '\n' << kSensorCsvV2Header << '\n';
}

bool SensorCsvV2Stream::write(const SensorRecord& r, const can::GpsAccuracy* acc, const can::GpsVelocity* vel) {
  if (!write_sensor_csv_v2_row(out_, r, acc, vel)) return ++skipped_, false;
  ++rows_;
  return true;
}

bool SensorCsvV2Stream::add(const can::AnyMessage& m, TimeUs t) {
  SensorRecord r;
  r.time_us = t;
  r.message = m;
  if (std::holds_alternative<can::ImuIncrement>(m)) {
    if (increments_ > 0 && t <= last_imu_us_) return ++skipped_, false;  // no interval
    const TimeUs interval = increments_ > 0 ? t - last_imu_us_ : 0;
    if (interval > 0 && (period_us_ == 0 || interval < period_us_)) period_us_ = interval;
    last_imu_us_ = t;
    if (++increments_ == 1) {
      held_ = r;
      return true;
    }
    r.dt_s = seconds<double>(2 * interval <= 3 * period_us_ ? interval : period_us_);
    if (increments_ == 2) {
      held_.dt_s = seconds<double>(period_us_);
      write(held_);
    }
    return write(r);
  }
  if (const auto* a = std::get_if<can::GpsAccuracy>(&m)) {
    skipped_ += has_acc_;  // an earlier one no fix took
    acc_ = *a, acc_us_ = t, has_acc_ = true;
    return true;
  }
  if (const auto* v = std::get_if<can::GpsVelocity>(&m)) {
    skipped_ += has_vel_;
    vel_ = *v, vel_us_ = t, has_vel_ = true;
    return true;
  }
  if (std::holds_alternative<can::GpsFix>(m)) {
    const bool a = has_acc_ && acc_us_ == t, v = has_vel_ && vel_us_ == t;
    skipped_ += (has_acc_ && !a) + (has_vel_ && !v);
    has_acc_ = has_vel_ = false;
    return write(r, a ? &acc_ : nullptr, v ? &vel_ : nullptr);
  }
  return write(r);
}

void SensorCsvV2Stream::finish() {
  if (increments_ == 1) ++skipped_;
  skipped_ += has_acc_ + has_vel_;
  increments_ = 0;
  has_acc_ = has_vel_ = false;
  out_.flush();
}

}  // namespace heliest::io

#pragma once
// The IMU front end: validation of one IMU sample before it may drive a step, the classification
// of the interval since the previous one (on time, lost frames to bridge, a gap too long to
// bridge), and the bridge itself (the last accepted sample held over the lost frames).
//
// The interval of a sample. A sample's own dt, when it has one (> 0), is its interval. A sample
// with dt 0 takes it from the time tags: the time since the previous accepted sample (the first
// one: the configured period). Real IMUs jitter (a 250 Hz IMU on a busy autopilot, +-10 %), so
// the time tags' interval is taken as it is up to 1.5 periods; beyond, frames were lost: the sample
// covers one period and the rest is bridged. The period there is the running mean of the intervals
// seen (an exponential average over about 8 samples, starting at the configured one), so an IMU
// at another rate than configured (286 Hz, 1 kHz) is followed after a few samples.

#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/samples.hpp"

namespace heliest {

/// Status::ok, non_finite_input (any field NaN/Inf), rate_out_of_range or
/// specific_force_out_of_range (an axis at or beyond its range: a saturated sensor reads its full
/// scale, so the sample is not the motion). dt is the sample's interval (its own, or the nominal).
template <typename Scalar>
Status check_imu(const ImuSample<Scalar>& s, Scalar dt, Scalar gyro_range_per_axis,
                 Scalar accelerometer_range_per_axis) {
  if (!is_finite(s.delta_theta) || !is_finite(s.delta_velocity) || !is_finite(s.dt) || !is_finite(dt))
    return Status::non_finite_input;
  const Scalar per = s.rates ? Scalar(1) : dt;
  if (!(s.delta_theta.cwiseAbs().maxCoeff() < gyro_range_per_axis * per)) return Status::rate_out_of_range;
  if (!(s.delta_velocity.cwiseAbs().maxCoeff() < accelerometer_range_per_axis * per))
    return Status::specific_force_out_of_range;
  return Status::ok;
}

/// Times the Estimator accepts: |t| < 2^62 us (146,000 years), so that the difference of any two
/// fits in a TimeUs. A hostile or corrupted time tag beyond is refused with Status::bad_time.
constexpr bool time_in_range(TimeUs t) { return t > -(TimeUs(1) << 62) && t < (TimeUs(1) << 62); }

enum class ImuInterval : std::uint8_t { on_time, lost_frames, too_long };

/// The interval from the previous accepted sample (at previous_us) to this one (at t_us, covering
/// dt seconds): lost frames when more than half a step is missing before it, too long beyond max_gap_us.
template <typename Scalar>
ImuInterval classify_interval(TimeUs previous_us, TimeUs t_us, Scalar dt, TimeUs max_gap_us, Scalar& missing) {
  missing = seconds<Scalar>(t_us - previous_us) - dt;
  if (t_us - previous_us > max_gap_us) return ImuInterval::too_long;
  return missing > Scalar(0.5) * dt ? ImuInterval::lost_frames : ImuInterval::on_time;
}

/// The IMU samples accepted so far, as far as the next one's admission and a bridge need them.
template <typename Scalar>
class ImuInput {
 public:
  struct Verdict {
    Status status = Status::ok;  ///< ok, bad_time, out_of_order, non_finite_input, *_out_of_range
    Scalar dt = Scalar(0);       ///< s: the sample's interval (its own, or the nominal one)
    ImuInterval interval = ImuInterval::on_time;
    Scalar missing = Scalar(0);  ///< s lost before the sample's interval (lost_frames)
  };

  /// Whether s may drive a step, and the interval since the last accepted sample.
  Verdict admit(const ImuSample<Scalar>& s, TimeUs nominal_period_us, Scalar gyro_range_per_axis,
                Scalar accelerometer_range_per_axis, TimeUs max_gap_us) const {
    Verdict v;
    if (!time_in_range(s.time_us)) return v.status = Status::bad_time, v;
    if (have_ && s.time_us <= last_.time_us) return v.status = Status::out_of_order, v;
    v.dt = interval_of(s, nominal_period_us);
    v.status = check_imu(s, v.dt, gyro_range_per_axis, accelerometer_range_per_axis);
    if (v.status == Status::ok && have_)
      v.interval = classify_interval(last_.time_us, s.time_us, v.dt, max_gap_us, v.missing);
    return v;
  }

  /// The interval a sample covers: its own dt, or from the time tags (see the top of this file).
  Scalar interval_of(const ImuSample<Scalar>& s, TimeUs nominal_period_us) const {
    if (s.dt > Scalar(0)) return s.dt;
    const Scalar period = period_ > Scalar(0) ? period_ : seconds<Scalar>(nominal_period_us);
    if (!have_) return period;
    const Scalar interval = seconds<Scalar>(s.time_us - last_.time_us);
    return interval <= Scalar(1.5) * period ? interval : period;
  }

  /// Accepts s (its interval dt) as the previous sample of the next; a sample without its own dt
  /// updates the running period with its time tags' interval (gaps of max_gap_us or more excluded).
  void accept(const ImuSample<Scalar>& s, Scalar dt, TimeUs nominal_period_us = 0, TimeUs max_gap_us = 0) {
    if (s.dt <= Scalar(0) && nominal_period_us > 0) {
      if (!(period_ > Scalar(0))) period_ = seconds<Scalar>(nominal_period_us);
      if (have_ && s.time_us - last_.time_us < max_gap_us)
        period_ += (seconds<Scalar>(s.time_us - last_.time_us) - period_) / Scalar(8);
    }
    last_ = s, last_dt_ = dt, have_ = true;
  }

  /// s: the running period of samples without their own dt (0 before the first).
  Scalar period() const { return period_; }

  /// The last accepted sample held over `missing` seconds: rates as they are, increments scaled
  /// by missing / its interval. Its time and dt are left as they were (the caller has `missing`).
  ImuSample<Scalar> bridge(Scalar missing) const {
    ImuSample<Scalar> b = last_;
    const Scalar scale = last_.rates ? Scalar(1) : missing / last_dt_;
    b.delta_theta *= scale;
    b.delta_velocity *= scale;
    return b;
  }

  bool have() const { return have_; }
  TimeUs last_us() const { return have_ ? last_.time_us : 0; }

 private:
  ImuSample<Scalar> last_;
  Scalar last_dt_ = Scalar(0);
  Scalar period_ = Scalar(0);
  bool have_ = false;
};

}  // namespace heliest

#pragma once
// Validation of one IMU sample before it may drive a step, and the classification of the interval
// since the previous one (on time, lost frames to bridge, a gap too long to bridge).

#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/common/time.hpp"
#include "heliest/estimator/samples.hpp"

namespace heliest {

/// Status::ok, non_finite_input (any field NaN/Inf), rate_out_of_range or
/// specific_force_out_of_range (an axis at or beyond its range: a saturated sensor reads its full
/// scale, so the sample is not the motion). dt is the sample's interval (its own, or the nominal).
template <typename Scalar>
Status check_imu(const ImuSample<Scalar>& s, Scalar dt, Scalar gyro_range_per_axis, Scalar accelerometer_range_per_axis) {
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

}  // namespace heliest

#pragma once
// Settings of the indirect attitude filter, in one plain struct. Defaults are the paper's figures.

#include <cmath>

#include "heliest/common/chi_square.hpp"
#include "heliest/math/types.hpp"

namespace heliest {


template <typename Scalar>
struct AttitudeFilterConfig {
  // Gyro noise of the Systron Donner QRS11-100-420 (section 3): sigma_r = 0.009 (deg/s)/sqrt(Hz)
  // rate white noise, sigma_w = 0.0005012 (deg/s)/sqrt(Hz) per sqrt(s) rate random walk.
  Scalar sigma_r = Scalar(0.009 * deg);     ///< rad/s/sqrt(Hz)
  Scalar sigma_w = Scalar(0.0005012 * deg); ///< rad/s^2/sqrt(Hz)

  // Attitude sensors (section 3): sigma = 0.01, taken as rad per sample.
  Scalar sigma_inclinometer = Scalar(0.01);  ///< rad, each of roll and pitch
  Scalar sigma_compass = Scalar(0.01);       ///< rad, yaw
  Scalar sigma_attitude = Scalar(0.01);      ///< rad per axis, whole-attitude measurement

  // Innovation gates: NIS thresholds (chi-square, 99.9 %). A gate <= 0 accepts everything.
  Scalar gate_inclinometer = Scalar(chi_square_999[2]);
  Scalar gate_compass = Scalar(chi_square_999[1]);
  Scalar gate_attitude = Scalar(chi_square_999[3]);

  // Initial error covariance (diagonal), used by initialise() without an explicit P0.
  Scalar initial_sigma_attitude = Scalar(0.05);               ///< rad per axis
  Scalar initial_sigma_bias = Scalar(0.5 * deg);     ///< rad/s per axis

  // Input sanity limits: samples outside them are rejected with a status, state untouched.
  /// rad/s: sanity limit on the norm |omega| of one sample (absurd input, Status::rate_out_of_range).
  /// Not the gyros' per-axis range: that is EstimatorConfig::gyro_range_per_axis (saturation).
  Scalar max_rate_norm = Scalar(10.0);
  Scalar min_dt = Scalar(1e-6);        ///< s
  Scalar max_dt = Scalar(1.0);         ///< s: longer intervals are gaps, not samples
  Scalar unit_tolerance = Scalar(1e-3);///< allowed | |q| - 1 | of a quaternion handed in
};

}  // namespace heliest

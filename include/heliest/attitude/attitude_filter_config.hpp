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

  /// The gyros' scale-factor error (1 sigma, a fraction: the data sheet's sensitivity tolerance).
  /// A scale error s turns a rotation by theta into an attitude error s theta, coherent over the
  /// rotation, which white rate noise cannot represent. Modelled as attitude noise that grows with
  /// the angle turned about each body axis: per step, var_i += sigma_gyro_scale^2 |dtheta_i| theta_c
  /// with theta_c = 1 rad, the coherence angle (exact for a rotation of 1 rad, conservative for
  /// oscillations below it, short for longer ones). 0, the paper's (a QRS11's scale is within
  /// 0.05 %): none.
  Scalar sigma_gyro_scale = Scalar(0);

  // Attitude sensors (section 3): sigma = 0.01, taken as rad per sample.
  Scalar sigma_inclinometer = Scalar(0.01);  ///< rad, each of roll and pitch
  Scalar sigma_compass = Scalar(0.01);       ///< rad, yaw
  Scalar sigma_attitude = Scalar(0.01);      ///< rad per axis, whole-attitude measurement

  // Innovation gates: NIS thresholds (chi-square, 99.9 %). A gate <= 0 accepts everything.
  Scalar gate_inclinometer = Scalar(chi_square_999[2]);
  Scalar gate_compass = Scalar(chi_square_999[1]);
  Scalar gate_attitude = Scalar(chi_square_999[3]);

  // Vector observations (attitude_filter_vectors.hpp): the accelerometer's specific force and the
  // magnetometer's field as directions, and the gyro at rest.
  Scalar sigma_gravity = Scalar(2 * deg);       ///< rad, direction noise of one specific-force sample
  Scalar sigma_field = Scalar(3 * deg);         ///< rad, direction noise of one magnetic-field sample (also its heading)
  Scalar sigma_zero_rate = Scalar(0.2 * deg);   ///< rad/s per axis, the mean gyro rate over a rest window
  Scalar gate_gravity = Scalar(chi_square_999[2]);
  Scalar gate_field = Scalar(chi_square_999[2]);
  Scalar gate_field_heading = Scalar(chi_square_999[1]);
  Scalar gate_zero_rate = Scalar(chi_square_999[3]);
  /// m/s^2: a measured or predicted specific force shorter than this has no usable direction
  /// (free fall); the gravity update then returns Status::degenerate_vector.
  Scalar min_specific_force = Scalar(0.05 * g0);
  /// A measured field shorter than this fraction of the reference field's norm has no usable
  /// direction (a dead or saturated-to-zero magnetometer): Status::degenerate_vector.
  Scalar min_field_ratio = Scalar(0.05);

  /// rad: the Euler-angle updates (inclinometers, compass) refuse an attitude whose pitch is within
  /// this angle of +-90 deg (Status::euler_singular): there roll and yaw are one rotation and the
  /// Euler Jacobian's 1/cos(pitch) grows without bound. 1 deg keeps the float build's Jacobian
  /// within about 1e-3 (relative; 6e-4 measured at 89 deg: rounding grows as eps / cos^2(pitch))
  /// and its roll and yaw within 4e-6 rad (eps / cos(pitch)). The linearisation itself needs
  /// cos(pitch) well above the attitude sigma; the vector updates have no such singularity.
  Scalar euler_singularity_margin = Scalar(1 * deg);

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

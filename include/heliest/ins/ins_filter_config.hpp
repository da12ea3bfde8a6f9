#pragma once
// Settings of the coupled inertial filter (ins_filter.hpp). Defaults: the paper's gyro and
// accelerometer figures (section 3), its GPS sigma, and the C-MIGITS-style 100 Hz increments.

#include "heliest/common/chi_square.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/ins/normal_gravity.hpp"
#include "heliest/math/types.hpp"

namespace heliest {

template <typename Scalar>
struct InsFilterConfig {
  // IMU noise (continuous-time densities, per axis).
  Scalar sigma_r = Scalar(0.009 * deg);      ///< gyro rate noise, rad/s/sqrt(Hz) (the paper's)
  Scalar sigma_w = Scalar(0.0005012 * deg);  ///< gyro bias random walk, rad/s^2/sqrt(Hz) (the paper's)
  Scalar sigma_q = Scalar(0.05);             ///< accelerometer noise, m/s^2/sqrt(Hz) (the paper's velocity random walk)
  Scalar sigma_accel_bias = Scalar(1e-4);    ///< accelerometer bias random walk, m/s^3/sqrt(Hz); 0 holds it constant

  // Aiding sensors (per axis, one sample).
  Scalar sigma_gps_position = Scalar(0.07);  ///< m (the paper's)
  Scalar sigma_gps_velocity = Scalar(0.05);  ///< m/s
  Scalar sigma_heading = Scalar(0.01);       ///< rad (the paper's compass)
  Scalar sigma_gravity = Scalar(2 * deg);    ///< rad, direction noise of a specific-force sample (tilt aid)
  Scalar sigma_field = Scalar(3 * deg);      ///< rad, direction noise of a magnetometer sample
  /// GPS antenna position in body axes from the IMU (m): a helicopter's antenna sits well off the IMU.
  Vector3<Scalar> lever_arm = Vector3<Scalar>::Zero();

  // Gates: NIS thresholds (chi-square, 99.9 %); <= 0 accepts everything.
  Scalar gate_gps_position = Scalar(chi_square_999[3]);
  Scalar gate_gps_velocity = Scalar(chi_square_999[3]);
  Scalar gate_gps_fix = Scalar(chi_square_999[6]);  ///< position and velocity in one update (6 dof)
  Scalar gate_heading = Scalar(chi_square_999[1]);
  Scalar gate_gravity = Scalar(chi_square_999[2]);
  Scalar gate_field = Scalar(chi_square_999[1]);

  // The start (initialise() without a covariance): 1 sigma per axis.
  Scalar initial_sigma_attitude = Scalar(0.05);        ///< rad
  Scalar initial_sigma_velocity = Scalar(0.5);         ///< m/s
  Scalar initial_sigma_position = Scalar(2.0);         ///< m
  Scalar initial_sigma_gyro_bias = Scalar(0.5 * deg);  ///< rad/s
  Scalar initial_sigma_accel_bias = Scalar(0.1);       ///< m/s^2

  /// Where the navigation frame is, and whether the Earth turns (normal_gravity.hpp).
  ins::NavFrame<Scalar> nav;

  // Input limits: an increment outside them is refused.
  Scalar min_dt = Scalar(1e-4);              ///< s
  Scalar max_dt = Scalar(0.1);               ///< s
  Scalar max_rate_norm = Scalar(20);         ///< rad/s, |dtheta| / dt
  Scalar max_specific_force = Scalar(200);   ///< m/s^2, |dv| / dt
  Scalar unit_tolerance = Scalar(1e-3);      ///< |q| - 1 accepted at initialise()
  /// A yaw measurement within this angle of pitch +-90 deg is refused (euler_singular).
  Scalar euler_singularity_margin = Scalar(1 * deg);
  Scalar min_field_ratio = Scalar(0.2);      ///< |m_body| / |m_ref| below this: degenerate
  Scalar min_specific_force = Scalar(1.0);   ///< m/s^2: below it a specific force has no usable direction
};

}  // namespace heliest

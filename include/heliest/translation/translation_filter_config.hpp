#pragma once
// Settings of the translational error-state filter, in one plain struct. Defaults are the paper's
// noise figures (section 3) and the C-MIGITS rates (GPS at 1 Hz).

#include "heliest/common/chi_square.hpp"

namespace heliest {

template <typename Scalar>
struct TranslationFilterConfig {
  // Accelerometers: sigma_q = 0.05 m/s/sqrt(s) velocity random walk, i.e. white acceleration noise of
  // spectral density Q = sigma_q^2 (eqs. 3-5), the same on each NED axis.
  Scalar sigma_q = Scalar(0.05);  ///< m/s/sqrt(s)

  // GPS position: sigma = 0.07 m per fix, per NED axis (R_k = sigma^2 I).
  Scalar sigma_gps = Scalar(0.07);  ///< m

  // Gravity in the navigation frame, g_n = [0, 0, +gravity] (NED: down is positive).
  Scalar gravity = Scalar(g0);  ///< m/s^2, standard gravity (constants.hpp)

  // Innovation gate on the GPS NIS: chi-square, 3 degrees of freedom, 99.9 %. <= 0 accepts everything.
  Scalar gate_gps = Scalar(chi_square_999[3]);
  // The same for a fix with velocity (position and velocity, 6 degrees of freedom, 99.9 %).
  Scalar gate_gps_with_velocity = Scalar(chi_square_999[6]);

  // Initial error covariance (diagonal), used by initialise() without an explicit P0.
  Scalar initial_sigma_position = Scalar(1.0);  ///< m per axis
  Scalar initial_sigma_velocity = Scalar(0.5);  ///< m/s per axis

  // Fixed-gain mode, for the smallest processors: no covariance propagation; every fix is fused with
  // the discrete steady-state gain of a filter receiving fixes every gps_period seconds.
  bool fixed_gain = false;
  Scalar gps_period = Scalar(1.0);  ///< s, the nominal interval between fixes (fixed-gain mode)

  // Input sanity limits: samples outside them are rejected with a status, state untouched.
  Scalar min_dt = Scalar(1e-6);                ///< s
  Scalar max_dt = Scalar(1.0);                 ///< s: longer intervals are gaps, not samples
  Scalar max_specific_force = Scalar(200.0);   ///< m/s^2 (about 20 g): above it a sample is absurd
  Scalar orthonormal_tolerance = Scalar(1e-3); ///< allowed max |C^T C - I| of a rotation handed in
};

}  // namespace heliest

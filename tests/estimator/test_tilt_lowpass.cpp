// The tilt low-pass in the gyros' frame (tilt_lowpass.hpp), sample by sample, typed over float and
// double. Oracles: a truth attitude turned by hand (Rodrigues) with an estimate knocked about by
// arbitrary "updates" (the frame must not see them), the exact transfer function of two backward-
// Euler stages (z-transform), and the mean lag of that cascade in closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "heliest/estimator/tilt_lowpass.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

template <typename S>
class TiltLowpassTest : public ::testing::Test {};
TYPED_TEST_SUITE(TiltLowpassTest, Scalars, ScalarNames);

constexpr TimeUs kWindow = 100000, kTau = 1000000;  // 10 Hz windows, tau = 1 s
constexpr int kSteps = 10;                          // IMU steps per window

// Gravity is constant in the truth's navigation frame; the estimate is the truth turned by an error
// that each window's "update" changes at random. The output, in the estimate's navigation axes,
// must be gravity seen through that window's error: C(q_est)^T C(q_true) (-g z), whatever came before.
TYPED_TEST(TiltLowpassTest, GravityStaysPutWhateverTheUpdatesDoToTheEstimate) {
  using S = TypeParam;
  Rng rng(5);
  TiltLowpass<S> lp;
  Quaternion<double> q_true, err = Quaternion<double>::from_rotation_vector(rng.normal3(0.3));
  const Eigen::Vector3d w = rng.normal3(0.8), g_down(0, 0, -g0);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    for (int i = 0; i < kSteps; ++i) {  // propagation: the truth's increment, applied to the estimate
      const Eigen::Vector3d dtheta = (w + rng.normal3(0.5)) * 0.01;
      const auto delta = Quaternion<double>::from_rotation_vector(dtheta);  // C(q') = C(delta) C(q)
      const Quaternion<double> before = q_true * err;
      q_true = (delta * q_true).normalized();
      const Quaternion<double> after = q_true * err;
      lp.propagate(before.cast<S>(), after.cast<S>(), S(dtheta.norm()), S(0.01));
    }
    err = (Quaternion<double>::from_rotation_vector(rng.normal3(0.05)) * err).normalized();  // an update
    const Quaternion<double> q_est = q_true * err;
    const Eigen::Matrix3d C_est = q_est.rotation_matrix(), C_true = q_true.rotation_matrix();
    const Eigen::Vector3d mean_nav = C_est.transpose() * (C_true * g_down);  // the window, estimate's axes
    const Vector3<S> out = lp.filter(mean_nav.cast<S>(), q_est.cast<S>(), (k + 1) * kWindow, kTau);
    worst = std::max(worst, (out.template cast<double>() - mean_nav).norm() / g0);
  }
  EXPECT_LT(worst, is_float<S> ? 2e-4 : 1e-10);
}

// A sine along the frame's north, at rest: the output's amplitude is |H(e^{i w T})| of the cascade
// H(z) = (k / (1 - (1 - k) z^-1))^2, k = T / (tau + T); at 1 Hz and 2 Hz about 1/40 and 1/158.
TYPED_TEST(TiltLowpassTest, AttenuatesASineAsTheTwoStagesTransferFunctionSays) {
  using S = TypeParam;
  for (const double f : {0.05, 1.0, 2.0}) {
    TiltLowpass<S> lp;
    const double T = kWindow * 1e-6, k = T / (kTau * 1e-6 + T);
    const std::complex<double> z = std::polar(1.0, -2 * pi * f * T);
    const double H = std::norm(k / (1.0 - (1.0 - k) * z));  // |stage|^2 = |cascade|
    double peak = 0;
    for (int n = 0; n < 4000; ++n) {
      const Eigen::Vector3d mean(std::sin(2 * pi * f * n * T), 0, -g0);
      const Vector3<S> out = lp.filter(mean.cast<S>(), Quaternion<S>(), n * kWindow, kTau);
      if (n > 2000) peak = std::max(peak, std::abs(double(out.x())));
    }
    EXPECT_NEAR(peak, H, 0.02 * H + (is_float<S> ? 1e-5 : 1e-9)) << f << " Hz";
  }
}

// Turning at a steady rate r: each stage's mean lag is (1 - k) / k windows, the cascade's twice
// that, in time and in angle turned (r times the time).
TYPED_TEST(TiltLowpassTest, TheLagsAreTheCascadesMeanDelay) {
  using S = TypeParam;
  TiltLowpass<S> lp;
  const double T = kWindow * 1e-6, k = T / (kTau * 1e-6 + T), r = 2.0;
  for (int n = 0; n < 400; ++n) {
    for (int i = 0; i < kSteps; ++i) lp.propagate(Quaternion<S>(), Quaternion<S>(), S(r * T / kSteps), S(T / kSteps));
    lp.filter(Vector3<S>(0, 0, -g0), Quaternion<S>(), n * kWindow, kTau);
  }
  const double lag = 2 * (1 - k) / k * T;
  EXPECT_NEAR(lp.lag_time(), lag, 1e-4 * lag);
  EXPECT_NEAR(lp.lag_turn(), r * lag, 1e-4 * r * lag);
  // The drift's sigma from them: sigma_s^2 turn + sigma_r^2 L + P_b L^2.
  EXPECT_NEAR(lp.lag_sigma(S(0.01), S(1e-3), S(1e-6)), std::sqrt(1e-4 * r * lag + 1e-6 * lag + 1e-6 * lag * lag), 1e-5);
  lp.reset();
  EXPECT_FALSE(lp.running());
}

}  // namespace
}  // namespace heliest::test

// The alignment in flight (ins_flight_alignment.hpp, eqs. I22-I23), float and double, on the banked
// turn of ins_flight.hpp (2.6 m/s^2 of centripetal acceleration on the rotating Earth, rolling and
// pitching on top): exact increments and velocities give back the true attitude at the end of the
// window, from a heading source whose roll and pitch are wrong by 10 and 5 deg (an attitude filter
// levelled by a pendulous tilt sensor in that turn); with noisy fixes, accelerometers and heading the
// error is consistent with eq. I23's covariance over a Monte Carlo (teeth: a covariance from fixes
// believed twice as good fails it); bad and degenerate input is refused.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

#include "heliest/common/chi_square.hpp"
#include "heliest/ins/ins_flight_alignment.hpp"
#include "heliest/math/euler.hpp"
#include "ins_flight.hpp"
#include "support.hpp"

namespace heliest::test {
namespace {

template <typename Scalar>
class InsFlightAlignment : public ::testing::Test {};
TYPED_TEST_SUITE(InsFlightAlignment, Scalars, ScalarNames);

// The window: the gyro frame from t_start, fixes at t1 and t2, 100 Hz steps.
constexpr double kDt = 0.01, kStart = 1.5, kT1 = 2.0, kT2 = 3.0;
constexpr int kSteps = 150;  // kStart to kT2

// The exact increments of the turn: the rate relative to NED (the gyros' less the Earth's turned into
// body axes: the gyro frame is fixed in the navigation frame) and the specific force, each integrated
// by Gauss-Legendre over the step.
struct Increments {
  std::vector<Vector3d> dtheta, dv;
};
Increments exact_increments(const Flight& fl) {
  Increments inc;
  for (int k = 0; k < kSteps; ++k) {
    const double t0 = kStart + k * kDt, t1 = t0 + kDt;
    inc.dtheta.push_back(gauss_legendre(t0, t1, 4, [&fl](double t) {
      return Vector3d(fl.gyro(t) - fl.attitude(t).transpose() * fl.nav.earth_rate());
    }));
    inc.dv.push_back(fl.dv(t0, t1));
  }
  return inc;
}

// The accumulator over the window, the two fixes' integrals at their step boundaries.
template <typename S>
struct Window {
  ins::GyroFrameIntegral<S> acc;
  ins::VelocityFix<S> f1, f2;
};
template <typename S>
Window<S> accumulate(const Flight& fl, const Increments& inc, double sigma_v, double sigma_q, Rng* rng) {
  Window<S> w;
  w.acc.reset();
  const int k1 = int(std::lround((kT1 - kStart) / kDt));
  for (int k = 0; k < kSteps; ++k) {
    if (k == k1) w.f1.U = w.acc.integral();
    Vector3d dv = inc.dv[std::size_t(k)];
    if (rng) dv += rng->normal3(sigma_q * std::sqrt(kDt));
    w.acc.propagate(inc.dtheta[std::size_t(k)].cast<S>(), dv.cast<S>(), S(kDt));
  }
  w.f2.U = w.acc.integral();
  const auto noisy = [&](double t) { return Vector3d(fl.velocity(t) + (rng ? rng->normal3(sigma_v) : Vector3d::Zero())); };
  w.f1.v = noisy(kT1).template cast<S>(), w.f2.v = noisy(kT2).template cast<S>();
  w.f1.t = S(0), w.f2.t = S(kT2 - kT1);
  w.f1.var_v = w.f2.var_v = S(sigma_v * sigma_v);
  return w;
}

template <typename S>
ins::FlightAlignmentInputs<S> inputs(const Flight& fl, const Quatd& heading_source, double var_heading, double sigma_q) {
  ins::FlightAlignmentInputs<S> in;
  in.gravity = fl.nav.gravity(fl.position((kT1 + kT2) / 2)).cast<S>();
  in.earth_rate = fl.nav.earth_rate().cast<S>();
  in.heading_source = heading_source.cast<S>();
  in.var_heading = S(var_heading);
  in.sigma_q = S(sigma_q);
  return in;
}

// The true attitude at t with Euler roll, pitch and yaw offset (JPL q, navigation to body).
Quatd offset_attitude(const Flight& fl, double t, double droll, double dpitch, double dyaw) {
  const Vector3d e = fl.euler(t);
  return quaternion_from_euler(Euler<double>{e.x() + droll, e.y() + dpitch, e.z() + dyaw});
}

TYPED_TEST(InsFlightAlignment, ExactIncrementsInATurnGiveBackTheAttitude) {
  using S = TypeParam;
  const Flight fl;
  const Increments inc = exact_increments(fl);
  const Window<S> w = accumulate<S>(fl, inc, 0, 0, nullptr);
  const Quatd truth = fl.truth(kT2).q;
  // The heading source's roll and pitch 10 and -5 deg off, its yaw the true one: what a tilt
  // sensor that reads the specific force leaves an attitude filter with in this turn.
  const Quatd source = offset_attitude(fl, kT2, 10 * deg, -5 * deg, 0);
  const auto a = ins::align_in_flight<S>(w.f1, w.f2, w.acc.frame(), inputs<S>(fl, source, 1e-4, 0.05));
  ASSERT_EQ(a.status, Status::ok);
  const double err = truth.angle_to(a.q.template cast<double>());
  std::printf("  attitude error %.2e deg (the heading source's tilt %.1f deg off)\n", err / deg, truth.angle_to(source) / deg);
  // The residue: Coriolis taken at the mean velocity and gravity at the mean position (1e-5 rad).
  EXPECT_LT(err, 5e-5 + 20 * Tol<S>::rel);
  // The acceleration is what the alignment sees through: r1 is 15 deg off the vertical here.
  EXPECT_GT(std::acos(-a.r1.template cast<double>().normalized().z()), 10 * deg);
  // Its covariance: symmetric positive definite, and about r1 the heading's variance.
  const Eigen::Matrix3d P = a.P.template cast<double>();
  EXPECT_LT((P - P.transpose()).norm(), 1e-12);
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(P).info(), Eigen::Success);
  const Vector3d e = a.r1.template cast<double>().normalized();
  const double k = e.dot(a.P_nav.template cast<double>() * e) / 1e-4;  // 1/k^2 of eq. I23
  EXPECT_GT(k, 1.0);
  EXPECT_LT(k, 1 / std::pow(std::cos(20 * deg), 2));
}

// Noisy fixes (0.1 m/s), accelerometers (0.05 m/s/sqrt(s)) and heading (1 deg): the error's NEES
// against eq. I23's covariance, over 1000 draws, inside the two-sided 99.9 % chi-square band of
// 3 x 1000 dof; a covariance made from fixes believed twice as good lies outside it.
TYPED_TEST(InsFlightAlignment, ItsCovarianceIsConsistentAndHasTeeth) {
  using S = TypeParam;
  const Flight fl;
  const Increments inc = exact_increments(fl);
  const double sv = 0.1, sq = 0.05, sh = 1 * deg;
  const int draws = 1000;
  Rng rng(2212);
  double nees = 0, nees_wrong = 0;
  const Quatd truth = fl.truth(kT2).q;
  for (int i = 0; i < draws; ++i) {
    const Window<S> w = accumulate<S>(fl, inc, sv, sq, &rng);
    const Quatd source = offset_attitude(fl, kT2, 8 * deg, -4 * deg, sh * rng.normal());
    const auto in = inputs<S>(fl, source, sh * sh, sq);
    const auto a = ins::align_in_flight<S>(w.f1, w.f2, w.acc.frame(), in);
    ASSERT_EQ(a.status, Status::ok);
    const Vector3d d = truth.small_angle_from(a.q.template cast<double>());  // body axes
    nees += d.dot(a.P.template cast<double>().inverse() * d);
    ins::VelocityFix<S> f1 = w.f1, f2 = w.f2;
    f1.var_v /= S(4), f2.var_v /= S(4);
    const auto b = ins::align_in_flight<S>(f1, f2, w.acc.frame(), in);
    nees_wrong += d.dot(b.P.template cast<double>().inverse() * d);
  }
  const double lo = chi_square_quantile(0.0005, 3 * draws) / draws, hi = chi_square_quantile(0.9995, 3 * draws) / draws;
  std::printf("  ANEES %.3f in [%.3f, %.3f]; fixes believed twice as good: %.3f\n", nees / draws, lo, hi,
              nees_wrong / draws);
  EXPECT_GT(nees / draws, lo);
  EXPECT_LT(nees / draws, hi);
  EXPECT_GT(nees_wrong / draws, hi);
}

// The test of another attitude's tilt against eq. I22's: the same attitude agrees; a turn about r1
// of any size (a heading difference) agrees; a tilt about an axis perpendicular to r1 agrees up to
// the chi-square bound of 2 dof on the joint covariance and not beyond it (the Mahalanobis distance
// worked out by hand: with P_other = 0 and P_nav s_t^2 there, the bound is s_t sqrt(13.8)).
TYPED_TEST(InsFlightAlignment, TheTiltTestBoundsTheTiltAlone) {
  using S = TypeParam;
  const Flight fl;
  const Increments inc = exact_increments(fl);
  const Window<S> w = accumulate<S>(fl, inc, 0.1, 0, nullptr);  // var_v from 0.1 m/s, exact values
  const auto a = ins::align_in_flight<S>(w.f1, w.f2, w.acc.frame(), inputs<S>(fl, fl.truth(kT2).q, 1e-4, 0.05));
  ASSERT_EQ(a.status, Status::ok);
  const Eigen::Vector3d e = a.r1.template cast<double>().normalized();
  const Eigen::Vector3d perp = e.unitOrthogonal();
  const double s_t = std::sqrt(perp.dot(a.P_nav.template cast<double>() * perp));
  const Matrix3<S> zero = Matrix3<S>::Zero();
  const auto turned = [&](const Eigen::Vector3d& axis_nav, double angle) {
    // q_other = q (x) q_corr with q_corr a navigation-frame turn (realignment.hpp's convention).
    const Quatd q_corr = Quatd::from_rotation_vector(-axis_nav * angle);
    return Quaternion<S>((a.q.template cast<double>() * q_corr).coeffs().template cast<S>());
  };
  EXPECT_TRUE(ins::tilts_agree(a, a.q, zero));
  for (const double heading : {0.01, 0.5, 2.5}) EXPECT_TRUE(ins::tilts_agree(a, turned(e, heading), zero)) << heading;
  const double bound = s_t * std::sqrt(13.815510557964274);
  EXPECT_TRUE(ins::tilts_agree(a, turned(perp, 0.97 * bound), zero));
  EXPECT_FALSE(ins::tilts_agree(a, turned(perp, 1.03 * bound), zero));
  // The other's own covariance widens it: with P_other = s_t^2 I the bound is sqrt(2) times as far.
  const Matrix3<S> P_other = Matrix3<S>::Identity() * S(s_t * s_t);
  EXPECT_TRUE(ins::tilts_agree(a, turned(perp, 1.38 * bound), P_other));
  EXPECT_FALSE(ins::tilts_agree(a, turned(perp, 1.45 * bound), P_other));
  ins::FlightAlignment<S> failed = a;
  failed.status = Status::degenerate_vector;
  EXPECT_FALSE(ins::tilts_agree(failed, a.q, zero));
}

TYPED_TEST(InsFlightAlignment, BadAndDegenerateInputIsRefused) {
  using S = TypeParam;
  const Flight fl;
  const Increments inc = exact_increments(fl);
  const Window<S> w = accumulate<S>(fl, inc, 0, 0, nullptr);
  const auto in = inputs<S>(fl, fl.truth(kT2).q, 1e-4, 0);
  // Fixes out of order or at one time.
  EXPECT_EQ(ins::align_in_flight<S>(w.f2, w.f1, w.acc.frame(), in).status, Status::bad_dt);
  EXPECT_EQ(ins::align_in_flight<S>(w.f1, w.f1, w.acc.frame(), in).status, Status::bad_dt);
  // Not finite.
  ins::VelocityFix<S> bad = w.f2;
  bad.v.x() = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(ins::align_in_flight<S>(w.f1, bad, w.acc.frame(), in).status, Status::non_finite_input);
  bad = w.f2;
  bad.t = std::numeric_limits<S>::infinity();
  EXPECT_EQ(ins::align_in_flight<S>(w.f1, bad, w.acc.frame(), in).status, Status::bad_dt);
  // A heading source pitched straight up: its x axis has no azimuth.
  auto up = in;
  up.heading_source = quaternion_from_euler(Euler<S>{S(0.1), S(pi / 2), S(0.3)});
  EXPECT_EQ(ins::align_in_flight<S>(w.f1, w.f2, w.acc.frame(), up).status, Status::degenerate_vector);
  // No force over the window (free fall: the fixes' velocities differ by gravity alone), so no tilt.
  ins::VelocityFix<S> g1 = w.f1, g2 = w.f2;
  g1.U.setZero(), g2.U.setZero();
  g2.v = g1.v + in.gravity * g2.t;
  auto none = in;
  none.earth_rate.setZero();
  EXPECT_EQ(ins::align_in_flight<S>(g1, g2, w.acc.frame(), none).status, Status::degenerate_vector);
}

}  // namespace
}  // namespace heliest::test

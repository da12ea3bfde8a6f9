// GPS fixes with their own accuracy and velocity (issue 12): a Monte Carlo on the analytic
// coordinated turn (support/trajectory.hpp, exact attitude), fixes arriving 0.2 s late (the exact
// late-fix path), each fix drawn with its own horizontal and vertical sigma (0.3..3 m, 1.5 times
// that vertically) and, in the velocity runs, its own velocity sigma (0.02..0.2 m/s). The noise is
// what the fix states: a filter using the per-fix accuracy must be consistent (NEES against the
// chi-square interval of the run mean), one that ignores it (the configured 1 m for every fix) must
// not be, and velocity aiding must shrink the velocity error against the trajectory's own.

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "heliest/common/chi_square.hpp"
#include "heliest/translation/translation_filter.hpp"
#include "support.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {

using Vec6d = Eigen::Matrix<double, 6, 1>;
using Mat6d = Eigen::Matrix<double, 6, 6>;

constexpr double kDt = 0.01;     // 100 Hz increments
constexpr int kPerFix = 100;     // 1 Hz fixes
constexpr int kDelay = 20;       // each fix fused 0.2 s after its time of validity
constexpr int kFixes = 40;
constexpr int kRuns = 48;
constexpr double kSigmaQ = 0.05;

struct Result {
  std::vector<double> nees;  ///< per fix (just after fusing it, at the fusion time): mean over runs
  double velocity_rms = 0;   ///< m/s, over all runs and the second half of the fixes
  int gated = 0;
};

enum class Mode { honest, ignore_accuracy, honest_with_velocity };

template <typename S>
Result monte_carlo(Mode mode) {
  using V3 = heliest::Vector3<S>;
  CoordinatedTurn traj;
  TranslationFilterConfig<S> cfg;
  cfg.sigma_q = S(kSigmaQ);
  cfg.sigma_gps = S(1.0);  // what a filter ignoring the fixes' accuracy uses
  cfg.initial_sigma_position = S(3.0);
  cfg.initial_sigma_velocity = S(1.0);
  Result res{std::vector<double>(kFixes, 0.0)};
  double v2 = 0;
  int nv = 0;
  for (int run = 0; run < kRuns; ++run) {
    Rng rng(0x6e5u * 1000 + std::uint64_t(run));
    TranslationFilter<S> f(cfg);
    const Vec6d sd(3, 3, 3, 1, 1, 1);
    Vec6d e0;
    for (int i = 0; i < 6; ++i) e0(i) = sd(i) * rng.normal();
    EXPECT_EQ(f.initialise(cast3<S>(traj.position(0) + e0.head<3>()), cast3<S>(traj.velocity(0) + e0.tail<3>())),
              Status::ok);
    int k = 0;
    const auto step = [&] {
      ++k;
      const double t1 = k * kDt;
      const Eigen::Vector3d dv = traj.delta_velocity(t1 - kDt, t1) + rng.normal3(kSigmaQ * std::sqrt(kDt));
      ASSERT_EQ(f.propagate_increment(cast3<S>(dv), cast33<S>(traj.attitude(t1)), S(kDt)), Status::ok);
    };
    for (int fix = 0; fix < kFixes; ++fix) {
      for (int i = 0; i < kPerFix; ++i) step();
      const double t_fix = k * kDt;
      const V3 r_at = f.position(), u_at = f.velocity();  // the nominal state at the fix's time
      const double sh = 0.3 * std::pow(10.0, rng.uniform()), sv = 1.5 * sh;
      const double svel = 0.02 * std::pow(10.0, rng.uniform());
      const Eigen::Vector3d z = traj.position(t_fix) + Eigen::Vector3d(sh * rng.normal(), sh * rng.normal(), sv * rng.normal());
      const Eigen::Vector3d zv = traj.velocity(t_fix) + rng.normal3(svel);
      for (int i = 0; i < kDelay; ++i) step();
      const S tau = S(kDelay * kDt);
      Status st;
      if (mode == Mode::honest_with_velocity)
        st = f.update_gps_fix_delayed(cast3<S>(z), r_at, cast3<S>(zv), u_at, tau, S(sh), S(sv), S(svel)).status;
      else if (mode == Mode::honest)
        st = f.update_gps_delayed(cast3<S>(z), r_at, tau, S(sh), S(sv)).status;
      else
        st = f.update_gps_delayed(cast3<S>(z), r_at, tau).status;
      EXPECT_TRUE(st == Status::ok || st == Status::rejected_by_gate) << to_string(st);
      const double t_now = k * kDt;
      Vec6d e;
      e << f.position().template cast<double>() - traj.position(t_now), f.velocity().template cast<double>() - traj.velocity(t_now);
      res.nees[fix] += e.dot(Eigen::LLT<Mat6d>(f.covariance().template cast<double>()).solve(e)) / kRuns;
      if (fix >= kFixes / 2) v2 += e.tail<3>().squaredNorm(), ++nv;
    }
    res.gated += int(f.counters().gps.gated);
  }
  res.velocity_rms = std::sqrt(v2 / nv);
  return res;
}

/// True when the run-mean NEES is consistent: 85 % of the fixes and the overall mean inside the
/// 95 % chi-square(6 kRuns)/kRuns interval (the fixes of one run are correlated: not 95 %).
bool consistent(const Result& r, const char* what) {
  const double lo = chi_square_quantile(0.025, 6.0 * kRuns) / kRuns, hi = chi_square_quantile(0.975, 6.0 * kRuns) / kRuns;
  int inside = 0;
  double mean = 0;
  for (const double v : r.nees) inside += (v >= lo && v <= hi), mean += v / double(r.nees.size());
  std::printf("  %s: mean NEES %.3f, %d of %d fixes inside [%.3f, %.3f], %d gated, velocity RMS %.4f m/s\n", what,
              mean, inside, int(r.nees.size()), lo, hi, r.gated, r.velocity_rms);
  return inside >= int(0.85 * double(r.nees.size())) && mean > lo && mean < hi;
}

template <typename S>
class GpsAccuracy : public ::testing::Test {};
TYPED_TEST_SUITE(GpsAccuracy, Scalars);

TYPED_TEST(GpsAccuracy, PerFixAccuracyIsConsistentAndIgnoringItIsNot) {
  EXPECT_TRUE(consistent(monte_carlo<TypeParam>(Mode::honest), "per-fix accuracy"));
  // The teeth: the same fixes fused with one configured sigma fail the same check.
  EXPECT_FALSE(consistent(monte_carlo<TypeParam>(Mode::ignore_accuracy), "configured sigma for every fix"));
}

TYPED_TEST(GpsAccuracy, VelocityAidingIsConsistentAndReducesTheVelocityError) {
  const Result pos = monte_carlo<TypeParam>(Mode::honest);
  const Result vel = monte_carlo<TypeParam>(Mode::honest_with_velocity);
  EXPECT_TRUE(consistent(vel, "position and velocity"));
  // An upper bound that does not come from the filter: just after a velocity fix the velocity error
  // is no larger than that fix's own (the posterior variance is at most the measurement's) plus the
  // random walk over the 0.2 s it is carried, so its RMS norm is at most
  // sqrt(3 (E[sigma_v^2] + sigma_q^2 tau)), E[sigma_v^2] = (0.2^2 - 0.02^2) / (2 ln 10) for the
  // log-uniform draw: 0.165 m/s. And it must be well below the position-only filter's.
  const double e_sv2 = (0.2 * 0.2 - 0.02 * 0.02) / (2 * std::log(10.0));
  EXPECT_LT(vel.velocity_rms, std::sqrt(3 * (e_sv2 + kSigmaQ * kSigmaQ * kDelay * kDt)));
  EXPECT_LT(vel.velocity_rms, 0.75 * pos.velocity_rms);
}

// The fix with velocity against the textbook joint update computed here in double with Eigen's
// general inverse (H = I6, one 6x6 S): prior at the fix Pg = Phi^-1 (P - Q) Phi^-T, K = Pg S^-1,
// the present state corrected by Phi K nu, P = Phi (I - K) Pg (I - K)^T Phi^T + Phi K R K^T Phi^T + Q.
TYPED_TEST(GpsAccuracy, FixWithVelocityIsTheJointSixRowUpdate) {
  using S = TypeParam;
  Rng rng(77);
  TranslationFilterConfig<S> cfg;
  cfg.sigma_q = S(0.3);
  TranslationFilter<S> f(cfg);
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = rng.normal();
  const Mat6d P0 = A * A.transpose() + Mat6d::Identity();  // correlated, well conditioned
  const Eigen::Vector3d r0(1, 2, 3), u0(0.5, -0.2, 0.1);
  ASSERT_EQ(f.initialise(cast3<S>(r0), cast3<S>(u0), P0.cast<S>()), Status::ok);
  const double tau = 0.3, sh = 0.8, sv = 1.3, svel = 0.25, q = 0.3 * 0.3;
  const Eigen::Vector3d r_at(0.9, 2.1, 3.2), u_at(0.4, -0.1, 0.0), z(1.5, 1.7, 2.6), zv(0.7, -0.4, 0.3);
  const auto res = f.update_gps_fix_delayed(cast3<S>(z), cast3<S>(r_at), cast3<S>(zv), cast3<S>(u_at), S(tau), S(sh),
                                            S(sv), S(svel));
  ASSERT_EQ(res.status, Status::ok);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Mat6d Phi = Mat6d::Identity(), Q;
  Phi.topRightCorner<3, 3>() = I * tau;
  Q << I * q * tau * tau * tau / 3, I * q * tau * tau / 2, I * q * tau * tau / 2, I * q * tau;
  const Mat6d Phi_inv = Phi.inverse();
  const Mat6d Pg = Phi_inv * (P0 - Q) * Phi_inv.transpose();
  Vec6d diag;
  diag << sh * sh, sh * sh, sv * sv, svel * svel, svel * svel, svel * svel;
  const Mat6d R = diag.asDiagonal();
  const Mat6d Sinv = (Pg + R).inverse();
  const Mat6d K = Pg * Sinv;
  Vec6d nu;
  nu << z - r_at, zv - u_at;
  const Vec6d dx = Phi * K * nu;
  const Mat6d IK = Mat6d::Identity() - K;
  const Mat6d P = Phi * (IK * Pg * IK.transpose() + K * R * K.transpose()) * Phi.transpose() + Q;
  const double tol = is_float<S> ? 2e-4 : 1e-10;
  EXPECT_NEAR(double(res.nis), nu.dot(Sinv * nu), tol * 10);
  EXPECT_LT((f.position().template cast<double>() - (r0 + dx.head<3>())).norm(), tol);
  EXPECT_LT((f.velocity().template cast<double>() - (u0 + dx.tail<3>())).norm(), tol);
  EXPECT_LT((f.covariance().template cast<double>() - P).cwiseAbs().maxCoeff(), tol * 10);
}

TYPED_TEST(GpsAccuracy, BadAccuraciesAreRefusedAndFixedGainHasNoVelocityUpdate) {
  using S = TypeParam;
  using V3 = Vector3<S>;
  TranslationFilterConfig<S> cfg;
  TranslationFilter<S> f(cfg);
  ASSERT_EQ(f.initialise(V3::Zero()), Status::ok);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const V3 z(S(0.1), S(0), S(0)), o = V3::Zero();
  EXPECT_EQ(f.update_gps_delayed(z, o, S(0), nan).status, Status::non_finite_input);
  EXPECT_EQ(f.update_gps_delayed(z, o, S(0), S(1), nan).status, Status::non_finite_input);
  EXPECT_EQ(f.update_gps_fix_delayed(z, o, o, o, S(0), S(1), S(1), nan).status, Status::non_finite_input);
  EXPECT_EQ(f.update_gps_fix_delayed(z, o, o, o, S(0), S(1), S(1), S(0)).status, Status::bad_noise);
  EXPECT_EQ(f.position(), o);  // nothing changed
  EXPECT_EQ(f.counters().gps.invalid, 4u);
  cfg.fixed_gain = true;
  TranslationFilter<S> g(cfg);
  ASSERT_EQ(g.initialise(V3::Zero()), Status::ok);
  EXPECT_EQ(g.update_gps_fix_delayed(z, o, o, o, S(0), S(1), S(1), S(0.1)).status, Status::bad_noise);
  // The vertical sigma is the horizontal one when not given: S is the same on all three axes.
  const auto r = f.update_gps_delayed(z, o, S(0), S(2));
  EXPECT_NEAR(double(r.S(2, 2)), double(r.S(0, 0)), 1e-6);
  const auto r2 = f.update_gps_delayed(V3(S(0.1), S(0), S(0)), f.position(), S(0), S(2), S(5));
  // S = P + R: the down axis carries 25 - 4 = 21 m^2 more noise than north.
  EXPECT_NEAR(double(r2.S(2, 2) - r2.S(0, 0)), 21.0, 1e-3);
}

}  // namespace
}  // namespace heliest::test

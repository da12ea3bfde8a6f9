// Consistency: translational NEES over a Monte Carlo on an analytic trajectory (the coordinated
// turn, exact attitude) with the paper's noise figures, against the 95 % chi-square interval.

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

constexpr double kImuDt = 0.01;    // 100 Hz, the C-MIGITS rate
constexpr int kImuPerFix = 100;    // GPS at 1 Hz
constexpr int kFixes = 60;         // one minute
constexpr int kRuns = 64;          // seeds
constexpr double kSigmaQ = 0.05;   // m/s/sqrt(s)
constexpr double kSigmaGps = 0.07; // m

/// The noise-free truth at every IMU instant, shared by all seeds.
struct Truth {
  std::vector<Eigen::Vector3d> r, u, f, dv;
  std::vector<Eigen::Matrix3d> C;
};

const Truth& truth() {
  static const Truth t = [] {
    CoordinatedTurn traj;
    Truth x;
    for (int k = 0; k <= kFixes * kImuPerFix; ++k) {
      const double tk = k * kImuDt;
      x.r.push_back(traj.position(tk));
      x.u.push_back(traj.velocity(tk));
      x.f.push_back(traj.specific_force(tk));
      x.C.push_back(traj.attitude(tk));
      x.dv.push_back(k == 0 ? Eigen::Vector3d::Zero() : traj.delta_velocity(tk - kImuDt, tk));
    }
    return x;
  }();
  return t;
}

double nees(const Vec6d& e, const Mat6d& P) { return e.dot(Eigen::LLT<Mat6d>(P).solve(e)); }

Mat6d per_axis(const Eigen::Matrix2d& p) {
  Mat6d P;
  P << Eigen::Matrix3d::Identity() * p(0, 0), Eigen::Matrix3d::Identity() * p(0, 1),
      Eigen::Matrix3d::Identity() * p(1, 0), Eigen::Matrix3d::Identity() * p(1, 1);
  return P;
}

struct Consistency {
  std::vector<double> prior, posterior;  ///< per fix: NEES averaged over the runs
  int gated = 0;                         ///< fixes the 99.9 % gate rejected, over all runs
};

/// Smallest m with P(X > m) < tail for X ~ Poisson(mean).
int poisson_upper(double mean, double tail) {
  double term = std::exp(-mean), cdf = term;
  int m = 0;
  while (1.0 - cdf >= tail) {
    ++m;
    term *= mean / m;
    cdf += term;
  }
  return m;
}

template <typename S>
Consistency monte_carlo(bool increments, bool fixed_gain) {
  using V3 = heliest::Vector3<S>;
  const Truth& x = truth();
  Consistency c{std::vector<double>(kFixes, 0.0), std::vector<double>(kFixes, 0.0)};
  heliest::TranslationFilterConfig<S> cfg;
  cfg.sigma_q = S(kSigmaQ);
  cfg.sigma_gps = S(kSigmaGps);
  cfg.fixed_gain = fixed_gain;
  cfg.gps_period = S(kImuPerFix * kImuDt);
  const auto ss = heliest::steady_state_translation_discrete<double>(kSigmaQ * kSigmaQ, kSigmaGps * kSigmaGps,
                                                                     kImuPerFix * kImuDt);
  for (int run = 0; run < kRuns; ++run) {
    Rng rng(0x5eed0000u + std::uint64_t(run));
    heliest::TranslationFilter<S> f(cfg);
    // Initial error drawn from the covariance the filter starts with (in fixed-gain mode the
    // steady state just after a fix, so that the first prior is the steady prior).
    const double sp = double(cfg.initial_sigma_position), sv = double(cfg.initial_sigma_velocity);
    const Mat6d P0 = fixed_gain ? per_axis(ss.P_posterior)
                                : Mat6d(Vec6d(sp * sp, sp * sp, sp * sp, sv * sv, sv * sv, sv * sv).asDiagonal());
    const Mat6d L = Eigen::LLT<Mat6d>(P0).matrixL();
    Vec6d n0;
    for (int i = 0; i < 6; ++i) n0(i) = rng.normal();
    const Vec6d e0 = L * n0;
    EXPECT_EQ(f.initialise(cast3<S>(x.r[0] + e0.head<3>()), cast3<S>(x.u[0] + e0.tail<3>())),
              Status::ok);
    for (int fix = 0; fix < kFixes; ++fix) {
      for (int i = 1; i <= kImuPerFix; ++i) {
        const int k = fix * kImuPerFix + i;
        const auto C = cast33<S>(x.C[k]);
        const Status s =
            increments
                ? f.propagate_increment(cast3<S>(x.dv[k] + rng.normal3(kSigmaQ * std::sqrt(kImuDt))), C,
                                        S(kImuDt))
                : f.propagate(cast3<S>(x.f[k] + rng.normal3(kSigmaQ / std::sqrt(kImuDt))), C, S(kImuDt));
        EXPECT_EQ(s, Status::ok);
      }
      const int k = (fix + 1) * kImuPerFix;
      const auto error = [&] {
        Vec6d e;
        e << f.position().template cast<double>() - x.r[k], f.velocity().template cast<double>() - x.u[k];
        return e;
      };
      c.prior[fix] += nees(error(), f.covariance().template cast<double>()) / kRuns;
      const V3 z = cast3<S>(x.r[k] + rng.normal3(kSigmaGps));
      const auto r = f.update_gps(z);
      EXPECT_TRUE(r.accepted() || r.status == Status::rejected_by_gate);
      c.posterior[fix] += nees(error(), f.covariance().template cast<double>()) / kRuns;
    }
    c.gated += f.counters().gps.gated;
  }
  return c;
}

void check(const Consistency& c, const char* what) {
  // A consistent filter's NIS is chi-square(3): the gate rejects 0.1 % of the fixes.
  const double expected_gated = 0.001 * kRuns * kFixes;
  std::printf("  %s: %d of %d fixes gated (%.2f expected)\n", what, c.gated, kRuns * kFixes, expected_gated);
  EXPECT_LE(c.gated, poisson_upper(expected_gated, 1e-4)) << what;
  // The mean of kRuns independent chi-square(6) NEES values, times kRuns, is chi-square(6 kRuns).
  const double lo = heliest::chi_square_quantile(0.025, 6.0 * kRuns) / kRuns;
  const double hi = heliest::chi_square_quantile(0.975, 6.0 * kRuns) / kRuns;
  for (const auto* series : {&c.prior, &c.posterior}) {
    int inside = 0;
    double mean = 0;
    for (const double v : *series) {
      inside += (v >= lo && v <= hi);
      mean += v / double(series->size());
    }
    std::printf("  %s, %s: mean NEES %.3f, %d of %d fixes inside [%.3f, %.3f]\n", what,
                series == &c.prior ? "before fixes" : "after fixes", mean, inside, int(series->size()), lo, hi);
    // 95 % of the fixes are expected inside. The fixes of one run are correlated, so the count
    // spreads more than a binomial one would: ask for 85 %.
    EXPECT_GE(inside, int(0.85 * double(series->size()))) << what;
    EXPECT_GT(mean, lo) << what;
    EXPECT_LT(mean, hi) << what;
  }
}

template <typename Scalar>
class Nees : public ::testing::Test {};
TYPED_TEST_SUITE(Nees, Scalars);

TYPED_TEST(Nees, SpecificForceFilterIsConsistent) { check(monte_carlo<TypeParam>(false, false), "specific force"); }
TYPED_TEST(Nees, IncrementFilterIsConsistent) { check(monte_carlo<TypeParam>(true, false), "increments"); }
TYPED_TEST(Nees, FixedGainMatchesSteadyState) { check(monte_carlo<TypeParam>(false, true), "fixed gain"); }

}  // namespace
}  // namespace heliest::test

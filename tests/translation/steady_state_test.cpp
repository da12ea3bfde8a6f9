// Eqs. 6-7 against the continuous Riccati equation integrated numerically (RK4), the discrete
// doubling solution against the filter's own Riccati recursion run to convergence, and the
// discrete gain over T tending to eq. 7 as T shrinks, with its order measured.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "heliest/translation/steady_state.hpp"
#include "heliest/translation/translation_filter.hpp"
#include "support.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {


/// Continuous Riccati equation of eq. 5 with a position measurement, in double:
/// Pdot = F P + P F^T + G Q G^T - P H^T R_c^-1 H P, F = [[0, 1], [0, 0]], G = [0; 1], H = [1 0].
Eigen::Matrix2d riccati_rhs(const Eigen::Matrix2d& P, double Q, double R_c) {
  Eigen::Matrix2d F;
  F << 0, 1, 0, 0;
  Eigen::Matrix2d GQG = Eigen::Matrix2d::Zero();
  GQG(1, 1) = Q;
  const Eigen::Vector2d PHt = P.col(0);
  return F * P + P * F.transpose() + GQG - PHt * PHt.transpose() / R_c;
}

/// Integrates from P = 0 with RK4 for 60 natural periods (step 1/200 of one); returns P and the
/// final |Pdot| relative to |P|, which shows that it converged.
Eigen::Matrix2d riccati_rk4(double Q, double R_c, double* residual) {
  const double wn = std::pow(Q / R_c, 0.25), h = 0.005 / wn;
  const int steps = int(60.0 / wn / h);
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  for (int i = 0; i < steps; ++i) {
    const Eigen::Matrix2d k1 = riccati_rhs(P, Q, R_c);
    const Eigen::Matrix2d k2 = riccati_rhs(P + 0.5 * h * k1, Q, R_c);
    const Eigen::Matrix2d k3 = riccati_rhs(P + 0.5 * h * k2, Q, R_c);
    const Eigen::Matrix2d k4 = riccati_rhs(P + h * k3, Q, R_c);
    P += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  *residual = (riccati_rhs(P, Q, R_c).array() / P.array()).abs().maxCoeff() / wn;
  return P;
}

template <typename Scalar>
class SteadyState : public ::testing::Test {
 protected:
  static constexpr double eps = std::numeric_limits<Scalar>::epsilon();
};
TYPED_TEST_SUITE(SteadyState, Scalars);

TYPED_TEST(SteadyState, ContinuousMatchesIntegratedRiccati) {
  using S = TypeParam;
  // The paper's figures (sigma_q = 0.05, sigma = 0.07 m at 1 Hz and 100 Hz), and far-off pairs.
  const double cases[][2] = {{0.0025, 0.0049}, {0.0025, 0.0049 * 0.01}, {1.0, 1e-4}, {1e-6, 10.0}, {40.0, 3.0}};
  for (const auto& c : cases) {
    double residual = 0;
    const Eigen::Matrix2d P_ode = riccati_rk4(c[0], c[1], &residual);
    ASSERT_LT(residual, 1e-12) << "RK4 reference did not converge";
    const auto ss = heliest::steady_state_translation<S>(S(c[0]), S(c[1]));
    ASSERT_EQ(ss.status, Status::ok);
    const Eigen::Matrix2d P = ss.P.template cast<double>();
    const Eigen::Vector2d K_ode = P_ode.col(0) / c[1];  // K = P H^T R_c^-1
    const double tol = 1e-9 + 20 * TestFixture::eps;
    const double dP = ((P - P_ode).array() / P_ode.array()).abs().maxCoeff();
    const double dK = ((ss.K.template cast<double>() - K_ode).array() / K_ode.array()).abs().maxCoeff();
    std::printf("  Q %g, R_c %g: eq. 6 vs RK4 %.2e, eq. 7 vs RK4 %.2e (relative)\n", c[0], c[1], dP, dK);
    EXPECT_LT(dP, tol) << "Q " << c[0] << " R_c " << c[1];
    EXPECT_LT(dK, tol);
    EXPECT_NEAR(double(ss.omega_n), std::pow(c[0] / c[1], 0.25), tol * std::pow(c[0] / c[1], 0.25));
  }
}

TYPED_TEST(SteadyState, RejectsBadNoise) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  EXPECT_EQ(heliest::steady_state_translation<S>(S(0), S(1)).status, Status::bad_noise);
  EXPECT_EQ(heliest::steady_state_translation<S>(S(1), S(-1)).status, Status::bad_noise);
  EXPECT_EQ(heliest::steady_state_translation<S>(nan, S(1)).status, Status::bad_noise);
  EXPECT_EQ(heliest::steady_state_translation_discrete<S>(S(1), S(1), S(0)).status, Status::bad_noise);
  EXPECT_EQ(heliest::steady_state_translation_discrete<S>(S(1), inf, S(1)).status, Status::bad_noise);
  EXPECT_EQ(heliest::steady_state_translation_discrete<S>(S(1), S(1), nan).status, Status::bad_noise);
}

double wn_T(double Q, double sigma2, double T) { return std::pow(Q / (sigma2 * T), 0.25) * T; }

struct ConvergedGain {
  Eigen::Vector2d K;        ///< per axis: position and velocity gain of the north axis
  Eigen::Matrix2d P_prior;  ///< north-axis block of P just before the last fix
  Eigen::Matrix2d P_post;   ///< and just after it
};

/// Runs the filter itself (covariance recursion, Joseph update) with a fix every T for 200 time
/// constants 1/(w_n T) of the recursion; the gain is read from P and S as K = P_prior H^T / S. (No
/// early exit on "no change": in float the recursion can stand still for a step before it converges.)
template <typename S>
ConvergedGain filter_gain(double Q, double sigma2, double T) {
  heliest::TranslationFilterConfig<S> cfg;
  cfg.sigma_q = S(std::sqrt(Q));
  cfg.gate_gps = S(0);
  cfg.max_dt = S(std::max(2.0, 2 * T));
  heliest::TranslationFilter<S> f(cfg);
  using V3 = heliest::Vector3<S>;
  EXPECT_EQ(f.initialise(V3::Zero()), Status::ok);
  const V3 hover(S(0), S(0), S(-heliest::g0));
  ConvergedGain g{Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  const int steps = int(200.0 / wn_T(Q, sigma2, T)) + 200;
  for (int i = 0; i < steps; ++i) {
    EXPECT_EQ(f.propagate(hover, heliest::Matrix3<S>::Identity(), S(T)), Status::ok);
    const heliest::Matrix6<double> P = f.covariance().template cast<double>();
    const auto r = f.update_gps(f.position(), S(std::sqrt(sigma2)));
    EXPECT_TRUE(r.accepted());
    g.K << P(0, 0) / double(r.S(0, 0)), P(3, 0) / double(r.S(0, 0));
    g.P_prior << P(0, 0), P(0, 3), P(3, 0), P(3, 3);
    const heliest::Matrix6<double> Pp = f.covariance().template cast<double>();
    g.P_post << Pp(0, 0), Pp(0, 3), Pp(3, 0), Pp(3, 3);
  }
  return g;
}

/// Rounding bound of a steady state computed in S: the recursion remembers about 1/(w_n T) steps,
/// so its rounding grows like eps / (w_n T).
template <typename S>
double recursion_tolerance(double Q, double sigma2, double T) {
  return 1e-12 + 16.0 * std::numeric_limits<S>::epsilon() / wn_T(Q, sigma2, T);
}

TYPED_TEST(SteadyState, DoublingMatchesFilterRecursion) {
  using S = TypeParam;
  const double Q = 0.0025;
  for (const double T : {1.0, 0.1, 0.01, 0.001}) {
    for (const double sigma2 : {0.0049, 0.0049 / T}) {  // sigma fixed; R_c = sigma^2 T fixed
      const ConvergedGain g = filter_gain<double>(Q, sigma2, T);  // the oracle: plain recursion, double
      const auto d = heliest::steady_state_translation_discrete<S>(S(Q), S(sigma2), S(T));
      ASSERT_EQ(d.status, Status::ok);
      const double tol = recursion_tolerance<S>(Q, sigma2, T);
      EXPECT_LT(((d.K.template cast<double>() - g.K).array() / g.K.array()).abs().maxCoeff(), tol) << "T " << T;
      EXPECT_LT(((d.P_prior.template cast<double>() - g.P_prior).array() / g.P_prior.array()).abs().maxCoeff(),
                tol);
      EXPECT_LT(((d.P_posterior.template cast<double>() - g.P_post).array() / g.P_post.array()).abs().maxCoeff(),
                tol);
      EXPECT_NEAR(double(d.S), g.P_prior(0, 0) + sigma2, tol * double(d.S));
      EXPECT_LE(d.iterations, 20);  // quadratic convergence: 2^20 fixes is far past any transient here
    }
  }
}

TYPED_TEST(SteadyState, FilterRecursionInScalarTracksDouble) {
  using S = TypeParam;
  const double Q = 0.0025, sigma2 = 0.0049;
  for (const double T : {1.0, 0.1, 0.01, 0.001}) {
    const ConvergedGain d = filter_gain<double>(Q, sigma2, T), s = filter_gain<S>(Q, sigma2, T);
    EXPECT_LT(((s.K - d.K).array() / d.K.array()).abs().maxCoeff(), recursion_tolerance<S>(Q, sigma2, T))
        << "T " << T;
  }
}

/// log2 of successive error ratios for T halving: the measured convergence order.
std::vector<double> orders(const std::vector<double>& err) {
  std::vector<double> p;
  for (size_t i = 1; i < err.size(); ++i) p.push_back(std::log2(err[i - 1] / err[i]));
  return p;
}

TYPED_TEST(SteadyState, DiscreteGainOverTTendsToEq7FirstOrderAtFixedRc) {
  using S = TypeParam;
  // R_c held fixed (sigma^2 = R_c / T), so w_n is fixed and the error should fall like w_n T.
  const double Q = 0.0025, R_c = 0.0049;
  const auto c = heliest::steady_state_translation<double>(Q, R_c);
  std::vector<double> err;
  for (int k = 2; k <= 8; ++k) {
    const double T = std::ldexp(1.0, -k);
    const ConvergedGain g = filter_gain<S>(Q, R_c / T, T);
    err.push_back(((g.K / T - c.K).array() / c.K.array()).abs().maxCoeff());
  }
  const std::vector<double> p = orders(err);
  for (size_t i = 0; i < p.size(); ++i) std::printf("  T = 2^-%zu: rel. error %.3e, order %.3f\n", i + 3, err[i + 1], p[i]);
  EXPECT_LT(err.back(), 0.01);
  EXPECT_NEAR(p.back(), 1.0, 0.05);
  EXPECT_NEAR(p[p.size() - 2], 1.0, 0.05);
}

TYPED_TEST(SteadyState, DiscreteGainOverTTendsToEq7AtFixedSigma) {
  using S = TypeParam;
  // The paper's case: sigma = 0.07 m per fix whatever the rate, so R_c = sigma^2 T shrinks with T
  // and w_n = (Q / R_c)^(1/4) grows: the error is first order in w_n T, i.e. of order 3/4 in T.
  const double Q = 0.0025, sigma2 = 0.0049;
  std::vector<double> err, wnT;
  for (int k = 3; k <= 9; ++k) {
    const double T = std::ldexp(1.0, -k);
    const auto c = heliest::steady_state_translation<double>(Q, sigma2 * T);
    const ConvergedGain g = filter_gain<S>(Q, sigma2, T);
    err.push_back(((g.K / T - c.K).array() / c.K.array()).abs().maxCoeff());
    wnT.push_back(c.omega_n * T);
  }
  const std::vector<double> p = orders(err);
  for (size_t i = 0; i < p.size(); ++i)
    std::printf("  T = 2^-%zu: w_n T %.3e, rel. error %.3e (%.3f w_n T), order in T %.3f\n", i + 4, wnT[i + 1],
                err[i + 1], err[i + 1] / wnT[i + 1], p[i]);
  EXPECT_NEAR(p.back(), 0.75, 0.03);
  // Leading term: the relative error approaches w_n T / sqrt(2).
  EXPECT_NEAR(err.back() / wnT.back(), 1.0 / std::sqrt(2.0), 0.02);
}

TYPED_TEST(SteadyState, DiscreteCovarianceTendsToEq6) {
  using S = TypeParam;
  const double Q = 0.0025, R_c = 0.0049;
  const auto c = heliest::steady_state_translation<double>(Q, R_c);
  double prev = 1e300;
  for (int k = 0; k <= 12; k += 3) {
    const double T = std::ldexp(1.0, -k);
    const auto d = heliest::steady_state_translation_discrete<S>(S(Q), S(R_c / T), S(T));
    ASSERT_EQ(d.status, Status::ok);
    const double e = ((d.P_prior.template cast<double>() - c.P).array() / c.P.array()).abs().maxCoeff();
    EXPECT_LT(e, prev);
    prev = e;
  }
  EXPECT_LT(prev, 2e-3);
}

}  // namespace
}  // namespace heliest::test

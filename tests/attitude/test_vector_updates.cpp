// The attitude filter's vector updates (issue 13), float and double, over random attitudes and
// pitch +-90 deg:
//  - the measurement models' Jacobians against central differences of their own residual, the
//    measurement generated from R_hat exp([delta x]) by Eigen's AngleAxis (so nothing of heliest's
//    quaternion or rotation code makes the oracle's measurement);
//  - the filter's update equals the Kalman update built from that numerical Jacobian (long double);
//  - the tangent basis is orthonormal and right-handed for every direction, poles included;
//  - degenerate and non-finite inputs give their status, counted invalid, state untouched;
//  - the Euler-angle updates near their own singularity: the Euler Jacobian against numerical
//    differences at 85, 89, 89.5 deg, and Status::euler_singular inside the margin.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "heliest/attitude/attitude_filter.hpp"
#include "support.hpp"
#include "support/linalg.hpp"

namespace heliest::test {
namespace {

using Mat6d = Eigen::Matrix<double, 6, 6>;
using Vec6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d small_rotation(const Eigen::Vector3d& d) {
  const double a = d.norm();
  if (a == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, d / a).toRotationMatrix();
}

/// The JPL quaternion whose body_to_nav is R: the components of Eigen's (Hamilton) quaternion of R.
template <typename S>
Quaternion<S> jpl_of(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond e(R);
  return Quaternion<S>(S(e.x()), S(e.y()), S(e.z()), S(e.w())).normalized();
}
/// body_to_nav of a JPL quaternion, by Eigen.
template <typename S>
Eigen::Matrix3d R_of(const Quaternion<S>& q) {
  return Eigen::Quaterniond(double(q[3]), double(q[0]), double(q[1]), double(q[2])).normalized().toRotationMatrix();
}
/// Rz(yaw) Ry(pitch) Rx(roll) by Eigen.
Eigen::Matrix3d zyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// The attitudes every model is checked at: random ones, and pitch +-90 deg (and 1e-7 rad off it)
/// with arbitrary roll and yaw.
std::vector<std::pair<Eigen::Matrix3d, std::string>> attitudes() {
  std::vector<std::pair<Eigen::Matrix3d, std::string>> v;
  Rng rng(7);
  for (int i = 0; i < 12; ++i) v.push_back({small_rotation(rng.unit3() * (pi * rng.uniform())), "random " + std::to_string(i)});
  for (double pitch : {pi / 2, -pi / 2, pi / 2 - 1e-7})
    for (const auto& ry : {std::pair<double, double>{0, 0}, {0.7, -2.1}, {-3.0, 1.2}, {2.5, 2.5}})
      v.push_back({zyx(ry.first, pitch, ry.second), "pitch " + std::to_string(pitch / deg) + " roll " +
                                                         std::to_string(ry.first) + " yaw " + std::to_string(ry.second)});
  v.push_back({Eigen::Matrix3d::Identity(), "level"});
  v.push_back({zyx(pi, 0, 0), "upside down"});
  return v;
}

/// Nav-frame reference vectors: vertical, vertical-ish, horizontal, and a dipping field.
std::vector<std::pair<Eigen::Vector3d, std::string>> references() {
  return {{{0, 0, -g0}, "gravity"},
          {{1.5, -0.7, -g0}, "gravity, accelerating"},
          {{4.0, 2.0, 0.0}, "horizontal"},
          {{0.2, 0.02, 0.45}, "field, dip 66 deg"},
          {{0.3, -0.1, 0.0}, "field, horizontal"},
          {{0.001, 0.0, -0.5}, "field, near vertical up"}};
}

template <typename S>
double jacobian_tol() {
  return is_float<S> ? 3e-6 : 1e-8;
}

template <typename Scalar>
class VectorUpdates : public ::testing::Test {};
TYPED_TEST_SUITE(VectorUpdates, Scalars, ScalarNames);

TYPED_TEST(VectorUpdates, TangentBasisIsOrthonormalAndRightHandedEverywhere) {
  using S = TypeParam;
  std::vector<Eigen::Vector3d> dirs = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                       -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ(),
                                       Eigen::Vector3d(0, 0, -0.0), Eigen::Vector3d(1e-30, 0, -1)};
  Rng rng(3);
  for (int i = 0; i < 200; ++i) dirs.push_back(rng.unit3());
  for (const auto& d : dirs) {
    const Vector3<S> u = (d.norm() > 0.5 ? d.normalized() : Eigen::Vector3d(0, 0, -1)).template cast<S>();
    const auto E = tangent_basis(u);
    const Eigen::Matrix3d B = (Eigen::Matrix<S, 3, 3>() << E, u).finished().template cast<double>();
    EXPECT_LT((B.transpose() * B - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 8 * double(std::numeric_limits<S>::epsilon()))
        << d.transpose();
    EXPECT_NEAR(B.determinant(), 1.0, 8 * double(std::numeric_limits<S>::epsilon())) << d.transpose();
  }
}

// d residual / d delta, by central differences on the model in double; the measurement made from
// R_hat exp([delta x]) by the oracle's own rotation code.
template <int Rows, typename Model>
Eigen::Matrix<double, Rows, 3> numerical_jacobian(const Eigen::Matrix3d& R_hat, const Model& residual_of_true_R,
                                                  double h = 1e-6) {
  Eigen::Matrix<double, Rows, 3> J;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * h;
    J.col(j) = (residual_of_true_R(R_hat * small_rotation(d)) - residual_of_true_R(R_hat * small_rotation(-d))) / (2 * h);
  }
  return J;
}

TYPED_TEST(VectorUpdates, DirectionJacobianMatchesCentralDifferences) {
  using S = TypeParam;
  double worst = 0;
  for (const auto& [R_hat, where] : attitudes()) {
    const Quaternion<S> q = jpl_of<S>(R_hat);
    const Eigen::Matrix3d R_q = R_of(q);  // exactly the attitude the filter holds
    for (const auto& [r, name] : references()) {
      const auto o = direction_observation<S>(q, r.template cast<S>(), (R_q.transpose() * r).template cast<S>(), S(0), S(0));
      ASSERT_EQ(o.status, Status::ok) << where << ", " << name;
      // At the truth the residual is zero (to rounding).
      EXPECT_LT(double(o.residual.norm()), 16 * double(std::numeric_limits<S>::epsilon())) << where << ", " << name;
      // The model in the scalar under test: in float, where u_z rounds to +-0 (pitch +-90 deg with
      // a vertical reference) the basis may take the other hemisphere's formula than in double, so
      // the residual is differenced in the same scalar (a larger step for float's rounding).
      const auto model = [&, r = r](const Eigen::Matrix3d& R_true) -> Eigen::Vector2d {  // a copy: C++17 lambdas cannot capture a binding
        return direction_observation<S>(q, r.template cast<S>(), (R_true.transpose() * r).template cast<S>(), S(0), S(0))
            .residual.template cast<double>();
      };
      const Eigen::Matrix<double, 2, 3> J = numerical_jacobian<2>(R_q, model, is_float<S> ? 1e-3 : 1e-6);
      const double err = (o.H.template cast<double>() - J).cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      EXPECT_LT(err, is_float<S> ? 3e-4 : 1e-8) << where << ", " << name << "\nH\n" << o.H << "\nnumerical\n" << J;
      EXPECT_GT(J.norm(), 1.0) << "the numerical Jacobian of a direction has rank 2, norm sqrt(2)";
    }
  }
  std::printf("direction model: max |H - numerical| = %.3g\n", worst);
}

TYPED_TEST(VectorUpdates, HeadingJacobianMatchesCentralDifferencesAboutTheVertical) {
  using S = TypeParam;
  double worst = 0;
  for (const auto& [R_hat, where] : attitudes()) {
    const Quaternion<S> q = jpl_of<S>(R_hat);
    const Eigen::Matrix3d R_q = R_of(q);
    for (const auto& [m_ref, name] : references()) {
      if (std::hypot(m_ref.x(), m_ref.y()) < 0.1 * m_ref.norm()) continue;  // no heading: see Degenerate
      const auto o = heading_observation<S>(q, (R_q.transpose() * m_ref).template cast<S>(), m_ref.template cast<S>(),
                                            vector_sensor_min_fraction<S>());
      ASSERT_EQ(o.status, Status::ok) << where << ", " << name;
      EXPECT_LT(std::fabs(double(o.residual(0))), 16 * double(std::numeric_limits<S>::epsilon()));
      const auto model = [&, m_ref = m_ref](const Eigen::Matrix3d& R_true) -> Eigen::Matrix<double, 1, 1> {
        return heading_observation<double>(q.template cast<double>().normalized(), R_true.transpose() * m_ref, m_ref,
                                           vector_sensor_min_fraction<double>())
            .residual;
      };
      // A rotation about the nav vertical, as a body-axes error: delta = R_hat^T e_z.
      const Eigen::Vector3d down_body = R_q.transpose() * Eigen::Vector3d::UnitZ();
      const double h = 1e-6;
      const double dz = (model(R_q * small_rotation(down_body * h)) - model(R_q * small_rotation(-down_body * h)))(0) / (2 * h);
      const Eigen::Vector3d Hd = o.H.transpose().template cast<double>();
      EXPECT_NEAR(Hd.dot(down_body), dz, jacobian_tol<S>()) << where << ", " << name;
      EXPECT_NEAR(dz, 1.0, 1e-8) << "a yaw rotation of eps moves the heading residual by eps";
      // Nothing on the tilt: H is orthogonal to both horizontal rotations.
      for (int k = 0; k < 2; ++k)
        EXPECT_LT(std::fabs(Hd.dot(R_q.transpose() * Eigen::Vector3d::Unit(k))), 8 * double(std::numeric_limits<S>::epsilon()));
      // For a horizontal reference that is the exact linearisation, all three columns.
      if (m_ref.z() == 0) {
        const Eigen::Matrix<double, 1, 3> J = numerical_jacobian<1>(R_q, model);
        const double err = (Hd.transpose() - J).cwiseAbs().maxCoeff();
        worst = std::max(worst, err);
        EXPECT_LT(err, jacobian_tol<S>()) << where << ", " << name << "\nH " << Hd.transpose() << "\nnumerical " << J;
      }
      // The noise scale: a field direction noise sigma moves the heading by sigma |w| / |w_h|.
      const double dip = std::atan2(m_ref.z(), std::hypot(m_ref.x(), m_ref.y()));
      EXPECT_NEAR(double(o.noise_scale), 1 / std::cos(dip), 1e-5);
    }
  }
  std::printf("heading model (horizontal references): max |H - numerical| = %.3g\n", worst);
}

TYPED_TEST(VectorUpdates, HeadingResidualIsTheWrappedAngleBetweenTheHorizontalFields) {
  using S = TypeParam;
  const Eigen::Vector3d m_ref(0.2, 0.0, 0.4);
  for (double yaw_error : {0.3, -1.2, 3.0, -3.0, pi - 1e-3}) {
    for (double pitch : {0.0, 0.6, pi / 2, -pi / 2}) {
      const Eigen::Matrix3d R_true = zyx(0.4, pitch, 1.0);
      // The estimate is the truth turned by -yaw_error about the nav vertical: the measured field
      // in nav axes by the estimate is the reference turned by -yaw_error, residual +yaw_error.
      const Eigen::Matrix3d R_hat = Eigen::AngleAxisd(-yaw_error, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_true;
      const auto o = heading_observation<S>(jpl_of<S>(R_hat), (R_true.transpose() * m_ref).template cast<S>(), m_ref.template cast<S>(),
                                            vector_sensor_min_fraction<S>());
      ASSERT_EQ(o.status, Status::ok);
      EXPECT_NEAR(double(o.residual(0)), yaw_error, is_float<S> ? 2e-6 : 1e-12) << yaw_error << " at pitch " << pitch;
    }
  }
}

// ---- the filter's updates against the Kalman update of the numerical Jacobian ---------------

Mat6d random_prior(Rng& rng) {
  Mat6d A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = rng.normal();
  const Mat6d P = A * A.transpose() * 2e-4 + Mat6d::Identity() * 1e-4;
  return (P + P.transpose()) / 2;
}

enum class Kind { gravity, field, heading, zero_rate };

template <typename S>
void check_filter_update(Kind kind, const Eigen::Matrix3d& R_truth, Rng& rng, const std::string& where) {
  AttitudeFilterConfig<S> cfg;
  cfg.gate_gravity = cfg.gate_field = cfg.gate_field_heading = cfg.gate_zero_rate = S(0);
  AttitudeFilter<S> f(cfg);
  // The estimate: the truth with a small error; the bias estimate off by a little.
  const Quaternion<S> q0 = jpl_of<S>(R_truth * small_rotation(rng.normal3(0.01)));
  const Eigen::Vector3d b0(0.001, -0.002, 0.0005);
  ASSERT_EQ(f.initialise(q0, b0.template cast<S>(), random_prior(rng).template cast<S>()), Status::ok);
  const Mat6d P = f.covariance().template cast<double>();
  const Eigen::Matrix3d R_hat = R_of(q0);
  const double sigma = 0.02;
  const Eigen::Vector3d a_nav(0.5, -0.3, 0.2), m_ref(0.2, 0.02, 0.45), m_ref_h(0.25, -0.05, 0.0);
  const Eigen::Vector3d f_nav = a_nav - Eigen::Vector3d(0, 0, g0);
  // At most 3 rows, stored in place (no heap buffer of one double for a 1-row model).
  using MatH = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 3, 6>;
  using VecZ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  using MatS = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  MatH H = MatH::Zero(kind == Kind::zero_rate ? 3 : kind == Kind::heading ? 1 : 2, 6);
  VecZ z;
  double r_sigma = sigma;
  switch (kind) {
    case Kind::gravity: {
      const Eigen::Vector3d fb = R_truth.transpose() * f_nav;
      const auto model = [&](const Eigen::Matrix3d& R) -> Eigen::Vector2d {
        return direction_observation<double>(q0.template cast<double>().normalized(), f_nav, R.transpose() * f_nav, 0, 0).residual;
      };
      H.leftCols(3) = numerical_jacobian<2>(R_hat, model);
      z = model(R_truth);
      const auto r = f.update_gravity_at(q0, fb.template cast<S>(), a_nav.template cast<S>(), S(sigma));
      ASSERT_EQ(r.status, Status::ok) << where;
      EXPECT_LT((r.innovation.template cast<double>() - z).norm(), is_float<S> ? 1e-5 : 1e-12) << where;
      EXPECT_EQ(f.counters().gravity.accepted, 1u);
      break;
    }
    case Kind::field: {
      const Eigen::Vector3d mb = R_truth.transpose() * m_ref * 3.0;  // any unit: the norm does not matter
      const auto model = [&](const Eigen::Matrix3d& R) -> Eigen::Vector2d {
        return direction_observation<double>(q0.template cast<double>().normalized(), m_ref, R.transpose() * m_ref, 0, 0).residual;
      };
      H.leftCols(3) = numerical_jacobian<2>(R_hat, model);
      z = model(R_truth);
      ASSERT_EQ(f.update_field_at(q0, mb.template cast<S>(), m_ref.template cast<S>(), S(sigma)).status, Status::ok) << where;
      EXPECT_EQ(f.counters().field.accepted, 1u);
      break;
    }
    case Kind::heading: {
      // A horizontal reference, where the heading model is the exact linearisation.
      const Eigen::Vector3d mb = R_truth.transpose() * m_ref_h;
      const auto model = [&](const Eigen::Matrix3d& R) -> Eigen::Matrix<double, 1, 1> {
        return heading_observation<double>(q0.template cast<double>().normalized(), R.transpose() * m_ref_h, m_ref_h, 0.01).residual;
      };
      H.leftCols(3) = numerical_jacobian<1>(R_hat, model);
      z = model(R_truth);
      // The heading's sigma is the direction sigma times |w| / |w_h| (w the measured field in nav
      // axes by the estimate: not quite horizontal, the estimate being off in tilt).
      const Eigen::Vector3d w = R_hat * mb;
      r_sigma = sigma * w.norm() / std::hypot(w.x(), w.y());
      ASSERT_EQ(f.update_field_heading_at(q0, mb.template cast<S>(), m_ref_h.template cast<S>(), S(sigma)).status, Status::ok) << where;
      EXPECT_EQ(f.counters().field.accepted, 1u);
      break;
    }
    case Kind::zero_rate: {
      const Eigen::Vector3d mean_rate(0.004, 0.001, -0.003);
      H.rightCols(3).setIdentity();  // w_m = b at rest
      z = mean_rate - b0;
      r_sigma = 0.003;
      ASSERT_EQ(f.update_zero_rate(mean_rate.template cast<S>(), S(r_sigma)).status, Status::ok) << where;
      EXPECT_EQ(f.counters().zero_rate.accepted, 1u);
      break;
    }
  }
  const int m = int(H.rows());
  const MatS Sd = H * P * H.transpose() + MatS::Identity(m, m) * r_sigma * r_sigma;
  const Vec6d dx = P * H.transpose() * solve_ld(Sd, z).template cast<double>();
  const Eigen::Vector3d dtheta = f.quaternion().small_angle_from(q0).template cast<double>();
  const Eigen::Vector3d db = f.bias().template cast<double>() - b0;
  const double tol = (is_float<S> ? 2e-3 : 1e-6) * dx.cwiseAbs().maxCoeff();
  EXPECT_LT((dtheta - dx.head<3>()).cwiseAbs().maxCoeff(), tol) << where << " attitude correction";
  EXPECT_LT((db - dx.tail<3>()).cwiseAbs().maxCoeff(), tol) << where << " bias correction";
  // Joseph form with the optimal gain: P+ = P - P H^T S^-1 H P.
  const Mat6d P_plus = P - P * H.transpose() * solve_ld(Sd, H * P).template cast<double>();
  EXPECT_LT((f.covariance().template cast<double>() - P_plus).cwiseAbs().maxCoeff(),
            (is_float<S> ? 3e-4 : 1e-10) * P.cwiseAbs().maxCoeff())
      << where << " covariance";
}

TYPED_TEST(VectorUpdates, FilterUpdatesMatchTheKalmanUpdateOfTheNumericalJacobian) {
  Rng rng(11);
  for (const auto& [R, where] : attitudes())
    for (Kind k : {Kind::gravity, Kind::field, Kind::heading, Kind::zero_rate})
      check_filter_update<TypeParam>(k, R, rng, where + " kind " + std::to_string(int(k)));
}

// ---- degenerate and non-finite input ------------------------------------------------------

template <typename S>
struct Snapshot {
  Vector4<S> q;
  Vector3<S> b;
  Matrix6<S> P;
  explicit Snapshot(const AttitudeFilter<S>& f) : q(f.quaternion().coeffs()), b(f.bias()), P(f.covariance()) {}
  bool same(const AttitudeFilter<S>& f) const {
    return q == f.quaternion().coeffs() && b == f.bias() && P == f.covariance();
  }
};

TYPED_TEST(VectorUpdates, DegenerateAndNonFiniteInputsGiveTheirStatusAndLeaveTheState) {
  using S = TypeParam;
  using V = Vector3<S>;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  AttitudeFilter<S> f;
  const Quaternion<S> q = jpl_of<S>(zyx(0.3, pi / 2, -1.0));
  const V fb(S(0), S(0), S(-g0)), zero = V::Zero(), m_ref(S(0.2), S(0.02), S(0.45)), mb(S(0.1), S(0.3), S(0.2));
  // Before initialisation.
  EXPECT_EQ(f.update_gravity_at(q, fb, zero).status, Status::not_initialised);
  EXPECT_EQ(f.update_field_at(q, mb, m_ref).status, Status::not_initialised);
  EXPECT_EQ(f.update_field_heading_at(q, mb, m_ref).status, Status::not_initialised);
  EXPECT_EQ(f.update_zero_rate(zero).status, Status::not_initialised);
  ASSERT_EQ(f.initialise(q, V(S(0.001), S(0), S(0))), Status::ok);
  const Snapshot<S> before(f);
  struct Case {
    Status got, want;
    const char* what;
  };
  const Case cases[] = {
      // Free fall: no specific force, or a predicted one of zero (a_nav = g).
      {f.update_gravity_at(q, zero, zero).status, Status::degenerate_vector, "f_body zero"},
      {f.update_gravity_at(q, V(S(0.1), S(0), S(0.2)), zero).status, Status::degenerate_vector, "f_body 0.22 m/s^2"},
      {f.update_gravity_at(q, fb, V(S(0), S(0), S(g0))).status, Status::degenerate_vector, "f_nav zero"},
      {f.update_gravity_at(q, V(S(1e-30), S(0), S(0)), zero).status, Status::degenerate_vector, "f_body subnormal-ish"},
      {f.update_gravity_at(q, V(nan, S(0), S(0)), zero).status, Status::non_finite_input, "f_body NaN"},
      {f.update_gravity_at(q, fb, V(S(0), inf, S(0))).status, Status::non_finite_input, "a_nav Inf"},
      {f.update_gravity_at(q, fb, zero, nan).status, Status::non_finite_input, "sigma NaN"},
      {f.update_gravity_at(Quaternion<S>(nan, S(0), S(0), S(1)), fb, zero).status, Status::non_finite_input, "q NaN"},
      {f.update_gravity_at(Quaternion<S>(S(0), S(0), S(0), S(2)), fb, zero).status, Status::not_unit_quaternion, "q not unit"},
      {f.update_field_at(q, zero, m_ref).status, Status::degenerate_vector, "m_body zero"},
      {f.update_field_at(q, mb * S(0.01), m_ref).status, Status::degenerate_vector, "m_body 1 % of the reference"},
      {f.update_field_at(q, mb, zero).status, Status::degenerate_vector, "m_ref zero"},
      {f.update_field_at(q, V(S(0), S(0), inf), m_ref).status, Status::non_finite_input, "m_body Inf"},
      {f.update_field_at(q, mb, m_ref, inf).status, Status::non_finite_input, "sigma Inf"},
      {f.update_field_heading_at(q, mb, V(S(0), S(0), S(0.5))).status, Status::degenerate_vector, "vertical reference"},
      {f.update_field_heading_at(q, mb, V(S(0.5) * vector_sensor_min_fraction<S>(), S(0), S(0.5))).status,
       Status::degenerate_vector, "reference 0.5 deg from the vertical"},
      // w = R(q) m_body vertical: the measured field along the body axis that points down.
      {f.update_field_heading_at(q, V(q.rotation_matrix() * V(S(0), S(0), S(1))), m_ref).status,
       Status::degenerate_vector, "measured field vertical"},
      {f.update_field_heading_at(q, zero, m_ref).status, Status::degenerate_vector, "m_body zero (heading)"},
      {f.update_field_heading_at(q, mb, V(nan, S(0), S(0))).status, Status::non_finite_input, "m_ref NaN (heading)"},
      {f.update_zero_rate(V(nan, S(0), S(0))).status, Status::non_finite_input, "rate NaN"},
      {f.update_zero_rate(V(S(1e3), S(0), S(0))).status, Status::rate_out_of_range, "rate absurd"},
      {f.update_zero_rate(zero, -inf).status, Status::non_finite_input, "sigma -Inf"},
  };
  for (const Case& c : cases) EXPECT_EQ(c.got, c.want) << c.what << ": " << to_string(c.got);
  EXPECT_TRUE(before.same(f));
  // Each case above counted invalid, and the calls before initialise() too (1, 2 and 1).
  EXPECT_EQ(f.counters().gravity.invalid, 10u);
  EXPECT_EQ(f.counters().field.invalid, 12u);
  EXPECT_EQ(f.counters().zero_rate.invalid, 4u);
  EXPECT_EQ(f.counters().gravity.accepted + f.counters().field.accepted + f.counters().zero_rate.accepted, 0u);
  // A gross outlier is gated, counted and changes nothing.
  const auto r = f.update_gravity_at(q, V(S(0), S(g0), S(0)), zero, S(0.01));  // 90 deg off
  EXPECT_EQ(r.status, Status::rejected_by_gate);
  EXPECT_EQ(f.counters().gravity.gated, 1u);
  EXPECT_TRUE(before.same(f));
}

TYPED_TEST(VectorUpdates, ConfigValidationCoversTheNewFields) {
  using S = TypeParam;
  using C = AttitudeFilterConfig<S>;
  EXPECT_EQ(AttitudeFilter<S>::validate(C()), Status::ok);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const std::vector<std::pair<S C::*, S>> bad = {
      {&C::sigma_gravity, S(0)},      {&C::sigma_field, S(-1)},        {&C::sigma_zero_rate, nan},
      {&C::gate_gravity, nan},        {&C::gate_field, nan},           {&C::gate_field_heading, nan},
      {&C::gate_zero_rate, nan},      {&C::min_specific_force, S(0)},  {&C::min_field_ratio, S(1)},
      {&C::min_field_ratio, S(0)},    {&C::euler_singularity_margin, S(0)},
      {&C::euler_singularity_margin, S(pi / 2)}};
  for (const auto& [member, value] : bad) {
    C c;
    c.*member = value;
    EXPECT_EQ(AttitudeFilter<S>::validate(c), Status::bad_noise) << double(value);
  }
}

// ---- Euler-angle updates near pitch +-90 deg (issue 13 part 7) ------------------------------

Eigen::Vector3d euler_of(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}

TYPED_TEST(VectorUpdates, EulerJacobianMatchesCentralDifferencesCloseToGimbalLock) {
  using S = TypeParam;
  for (double pitch_deg : {85.0, 89.0, 89.5, -85.0, -89.0, -89.5}) {
    const double pitch = pitch_deg * deg;
    for (const auto& ry : {std::pair<double, double>{0.3, -1.0}, {-2.0, 2.8}}) {
      const Quaternion<S> q = jpl_of<S>(zyx(ry.first, pitch, ry.second));
      const Eigen::Matrix3d R = R_of(q);
      // Central differences in double with a step well inside the 1/cos(pitch) scale.
      const double c = std::cos(pitch), h = 1e-4 * c;
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * h;
        const Eigen::Vector3d diff = euler_of(R * small_rotation(d)) - euler_of(R * small_rotation(-d));
        for (int i = 0; i < 3; ++i) J(i, j) = std::remainder(diff(i), two_pi) / (2 * h);
      }
      const Eigen::Matrix3d E = euler_jacobian(euler_from_quaternion(q)).template cast<double>();
      // float: the angles are rounded to eps / cos(pitch), the 1/cos entries to eps / cos^2.
      const double eps = double(std::numeric_limits<S>::epsilon());
      const double tol = 16 * eps / (c * c) + 1e-7;
      const double err = (E - J).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff();
      EXPECT_LT(err, tol) << "pitch " << pitch_deg << "\nE\n" << E << "\nnumerical\n" << J;
      std::printf("pitch %6.1f deg: relative |E - numerical| = %.3g (tolerance %.3g)\n", pitch_deg, err, tol);
    }
  }
}

TYPED_TEST(VectorUpdates, EulerUpdatesRefuseTheSingularityInsideTheMargin) {
  using S = TypeParam;
  AttitudeFilterConfig<S> cfg;
  const double margin = double(cfg.euler_singularity_margin);
  ASSERT_NEAR(margin, 1 * deg, 1e-9);
  for (double sign : {1.0, -1.0}) {
    for (double off_deg : {0.0, 0.2, 0.5, 0.99}) {  // inside the margin: refused
      AttitudeFilter<S> f(cfg);
      const Quaternion<S> q = jpl_of<S>(zyx(0.4, sign * (pi / 2 - off_deg * deg), 1.1));
      ASSERT_EQ(f.initialise(q), Status::ok);
      const Snapshot<S> before(f);
      EXPECT_EQ(f.update_inclinometers(S(0.4), S(sign * (pi / 2 - off_deg * deg))).status, Status::euler_singular) << off_deg;
      EXPECT_EQ(f.update_compass(S(1.1)).status, Status::euler_singular) << off_deg;
      EXPECT_EQ(f.update_inclinometers_at(q, S(0.4), S(0)).status, Status::euler_singular);
      EXPECT_EQ(f.update_compass_at(q, S(1.1)).status, Status::euler_singular);
      EXPECT_EQ(f.counters().inclinometer.invalid, 2u);
      EXPECT_EQ(f.counters().compass.invalid, 2u);
      EXPECT_TRUE(before.same(f));
      // The vector updates have no such singularity.
      const Eigen::Vector3d fb = R_of(q).transpose() * Eigen::Vector3d(0, 0, -g0);
      EXPECT_EQ(f.update_gravity(fb.template cast<S>(), Vector3<S>::Zero()).status, Status::ok);
    }
    for (double off_deg : {1.01, 1.5, 5.0}) {  // outside: used
      AttitudeFilter<S> f(cfg);
      const double pitch = sign * (pi / 2 - off_deg * deg);
      ASSERT_EQ(f.initialise(jpl_of<S>(zyx(0.4, pitch, 1.1))), Status::ok);
      EXPECT_EQ(f.update_inclinometers(S(0.4), S(pitch)).status, Status::ok) << off_deg;
      EXPECT_EQ(f.update_compass(S(1.1)).status, Status::ok) << off_deg;
    }
  }
  // The status-name table is complete: every enumerator up to the last has its own sentence.
  for (int k = 0; k <= int(Status::not_used); ++k)
    EXPECT_STRNE(to_string(Status(k)), "unknown status") << k;
}

}  // namespace
}  // namespace heliest::test

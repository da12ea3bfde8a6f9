// Noise-free propagation on analytic trajectories with exact attitude: the nominal position and
// velocity must match the analytic ones to integration error (and rounding), with the order of the
// integration measured on a trajectory where it is not exact.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "heliest/translation/translation_filter.hpp"
#include "support.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {


enum class Form { specific_force, increment };

struct RunError {
  double position = 0;  ///< max |r_m - r_t| over the run, m
  double velocity = 0;  ///< max |u_m - u_t|, m/s
  double scale = 0;     ///< max |r_t|, for the rounding bound
  int steps = 0;
};

template <typename S>
RunError run(const Trajectory& traj, Form form, double dt, double t_end) {
  using V3 = heliest::Vector3<S>;
  heliest::TranslationFilter<S> f;
  EXPECT_EQ(f.initialise(cast3<S>(traj.position(0)), cast3<S>(traj.velocity(0))),
            Status::ok);
  RunError e;
  e.steps = int(std::lround(t_end / dt));
  for (int k = 1; k <= e.steps; ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    const auto C = cast33<S>(traj.attitude(t1));
    const Status s = form == Form::specific_force
                         ? f.propagate(cast3<S>(traj.specific_force(t1)), C, S(dt))
                         : f.propagate_increment(cast3<S>(traj.delta_velocity(t0, t1)), C, S(dt));
    EXPECT_EQ(s, Status::ok);
    const V3 r = f.position(), u = f.velocity();
    e.position = std::max(e.position, (r.template cast<double>() - traj.position(t1)).norm());
    e.velocity = std::max(e.velocity, (u.template cast<double>() - traj.velocity(t1)).norm());
    e.scale = std::max(e.scale, traj.position(t1).norm());
  }
  return e;
}

/// A generous bound on accumulated rounding: every step may lose a few ulp of the largest value.
template <typename S>
double rounding_bound(const RunError& e) {
  return 8.0 * e.steps * std::numeric_limits<S>::epsilon() * (e.scale + 1.0);
}

template <typename Scalar>
class Propagation : public ::testing::Test {};
TYPED_TEST_SUITE(Propagation, Scalars);

TYPED_TEST(Propagation, ConstantAccelerationWithTurningBodyIsExact) {
  using S = TypeParam;
  ConstantAcceleration traj;
  traj.rate = 0.4;  // the body turns, the NED acceleration stays constant
  const RunError e = run<S>(traj, Form::specific_force, 0.01, 10.0);
  // Trapezoidal acceleration is exact for a constant (indeed linear) NED acceleration.
  EXPECT_LT(e.position, rounding_bound<S>(e));
  EXPECT_LT(e.velocity, rounding_bound<S>(e));
}

TYPED_TEST(Propagation, ConstantAccelerationIncrementsAreExact) {
  using S = TypeParam;
  ConstantAcceleration traj;  // constant attitude: the increment is exactly C^T (a - g) dt
  const RunError e = run<S>(traj, Form::increment, 0.01, 10.0);
  EXPECT_LT(e.position, rounding_bound<S>(e));
  EXPECT_LT(e.velocity, rounding_bound<S>(e));
}

/// Error at dt and dt/2 on a trajectory where the integration is not exact; the order is measured
/// in double (float rounding swamps the difference) and float must track double to its rounding.
template <typename S>
void check_second_order(const Trajectory& traj, Form form, double dt, double t_end, const char* what) {
  const RunError coarse_d = run<double>(traj, form, dt, t_end), fine_d = run<double>(traj, form, dt / 2, t_end);
  const double order = std::log2(coarse_d.position / fine_d.position);
  std::printf("  %s: position error %.3e m (dt %.3g s), %.3e m (dt %.3g s), order %.2f\n", what,
              coarse_d.position, dt, fine_d.position, dt / 2, order);
  EXPECT_NEAR(order, 2.0, 0.15) << what;
  EXPECT_NEAR(std::log2(coarse_d.velocity / fine_d.velocity), 2.0, 0.25) << what;
  if constexpr (!std::is_same_v<S, double>) {
    const RunError e = run<S>(traj, form, dt, t_end);
    EXPECT_LT(e.position, coarse_d.position + rounding_bound<S>(e)) << what;
    EXPECT_LT(e.velocity, coarse_d.velocity + rounding_bound<S>(e)) << what;
  }
}

TYPED_TEST(Propagation, CoordinatedTurnSpecificForceIsSecondOrder) {
  check_second_order<TypeParam>(CoordinatedTurn{}, Form::specific_force, 0.02, 30.0,
                                "turn, specific force");
}

TYPED_TEST(Propagation, CoordinatedTurnIncrementsAreSecondOrder) {
  check_second_order<TypeParam>(CoordinatedTurn{}, Form::increment, 0.02, 30.0, "turn, increments");
}

TYPED_TEST(Propagation, RotatingConstantAccelerationIncrementsAreSecondOrder) {
  ConstantAcceleration traj;
  traj.rate = 0.8;  // the mean-rotation approximation of the increment is what errs here
  check_second_order<TypeParam>(traj, Form::increment, 0.02, 10.0, "rotating body, increments");
}

TYPED_TEST(Propagation, CoordinatedTurnAt100HzIsCentimetreExact) {
  using S = TypeParam;
  // The C-MIGITS rate: over a minute of turning the dead-reckoned error stays far below GPS noise.
  for (const Form form : {Form::specific_force, Form::increment}) {
    const RunError e = run<S>(CoordinatedTurn{}, form, 0.01, 60.0);
    EXPECT_LT(e.position, 0.01);
    EXPECT_LT(e.velocity, 1e-3);
  }
}

}  // namespace
}  // namespace heliest::test

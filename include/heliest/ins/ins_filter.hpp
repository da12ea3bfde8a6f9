#pragma once
// heliest::InsFilter: a GPS-aided inertial navigator, one error-state Kalman filter coupling attitude,
// velocity, position and both sensor biases (docs/ins.md). The unit the paper flew, the C-MIGITS II,
// is such a coupled GPS/INS: GPS velocity and position make the tilt observable through the velocity
// error whatever the vehicle's acceleration, where the paper's decoupled filters take their tilt from
// inclinometers that read the specific force.
//
// Nominal state (ins_nominal.hpp): JPL quaternion q, NED velocity v and position p, gyro and
// accelerometer biases, propagated from delta-theta and delta-v increments (eq. 10 with coning,
// eq. I5 with sculling, eq. I6). Error state (ins_types.hpp, 15): the paper's delta-theta, delta-v,
// delta-p, delta-b_g, delta-b_a; covariance by eqs. I8-I14. Updates (eq. I15-I19): GPS position and
// velocity at the antenna (lever arm), yaw, the magnetometer's heading, and the accelerometer's
// direction as an optional tilt aid; each gated on its NIS, Joseph form, then the error is injected
// into the nominal state and reset to zero.
//
// Fixed-size Eigen only: no heap, no exceptions, nothing blocking. Every call returns a Status; a
// rejected input leaves the state exactly as it was.

#include <cmath>
#include <cstdint>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "heliest/attitude/gyro_integrator.hpp"
#include "heliest/attitude/vector_observations.hpp"
#include "heliest/attitude/vector_sensors.hpp"
#include "heliest/common/finite.hpp"
#include "heliest/common/innovation.hpp"
#include "heliest/common/status.hpp"
#include "heliest/common/update_result.hpp"
#include "heliest/ins/ins_covariance.hpp"
#include "heliest/ins/ins_filter_config.hpp"
#include "heliest/ins/ins_measurements.hpp"
#include "heliest/ins/ins_nominal.hpp"
#include "heliest/ins/ins_process_noise.hpp"
#include "heliest/ins/ins_transition.hpp"
#include "heliest/ins/ins_types.hpp"
#include "heliest/math/euler.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/spd_solve.hpp"

namespace heliest {

struct InsCounters {
  std::uint32_t propagations = 0;
  std::uint32_t rejected_propagations = 0;
  UpdateCounters gps_position, gps_velocity, heading, gravity, field;
};

template <typename Scalar>
class InsFilter {
 public:
  using Config = InsFilterConfig<Scalar>;
  using State = ins::NominalState<Scalar>;
  using Quat = Quaternion<Scalar>;
  using Vec3 = Vector3<Scalar>;
  using Mat3 = Matrix3<Scalar>;
  using Vec15 = ins::Vector15<Scalar>;
  using Mat15 = ins::Matrix15<Scalar>;

  /// The settings are validated as by set_config(): an invalid config is kept, reported by
  /// config_status() and by initialise(), and the filter stays uninitialised.
  explicit InsFilter(const Config& config = Config()) : config_(config), config_status_(validate(config)) {}

  /// Starts at x0 with the configured diagonal covariance.
  Status initialise(const State& x0);
  /// Starts at x0 with covariance P0 (symmetric positive definite).
  Status initialise(const State& x0, const Mat15& P0);
  /// Forgets the state and the counters.
  void reset() {
    initialised_ = false;
    counters_ = {};
  }

  // ---- propagation (eqs. 10, I5-I14) ------------------------------------------------------

  /// One IMU step: delta-theta (rad) and delta-v (m/s) accumulated over the last dt seconds, as a
  /// C-MIGITS or a PX4 IMU delivers them. Status: ok, not_initialised, bad_dt, non_finite_input,
  /// rate_out_of_range, specific_force_out_of_range (the state untouched unless ok).
  Status propagate(const Vec3& delta_theta, const Vec3& delta_v, Scalar dt);

  // ---- updates (eqs. I15-I19, late ones I21) ----------------------------------------------

  /// When a measurement was taken (docs/ins.md, "Late measurements", eq. I21): x, the nominal state
  /// at its time (the Estimator's step history records it; the biases are the present ones), and
  /// tau, the seconds from then to the last step. tau = 0 (now()): the present state, an ordinary
  /// update. A late measurement is fused at its own time: the prior there recovered from the present
  /// one over tau (Phi and Q_d of the last step's rate and force over tau), updated in Joseph form
  /// and carried forward; with no update in between and a steady rate and force, exactly the
  /// measurement fused on time.
  struct Epoch {
    State x;
    Scalar tau = Scalar(0);
  };
  Epoch now() const { return Epoch{x_, Scalar(0)}; }

  /// GPS position of the antenna (NED from the origin, m). sigma <= 0: config sigma_gps_position.
  UpdateResult<Scalar, 3> update_gps_position(const Vec3& p_antenna, Scalar sigma = Scalar(0));
  /// GPS velocity of the antenna (NED, m/s). sigma <= 0: config sigma_gps_velocity.
  UpdateResult<Scalar, 3> update_gps_velocity(const Vec3& v_antenna, Scalar sigma = Scalar(0));
  /// Yaw psi (rad, the Euler yaw of the body, e.g. from a compass or a dual-antenna GPS).
  /// euler_singular within config euler_singularity_margin of pitch +-90 deg.
  UpdateResult<Scalar, 1> update_yaw(Scalar yaw, Scalar sigma = Scalar(0));
  /// The magnetometer's heading only (vector_observations.hpp heading_observation: m_body against
  /// the reference field m_ref, NED; a disturbed field turns the heading, never the tilt).
  UpdateResult<Scalar, 1> update_field_heading(const Vec3& m_body, const Vec3& m_ref, Scalar sigma = Scalar(0));
  /// The accelerometer as an optional tilt aid (GPS makes the tilt observable without it; in a
  /// manoeuvre the specific force is not gravity): f_body against the predicted C(q) (a_nav - g),
  /// a_nav the acceleration the caller knows (zero in hover).
  UpdateResult<Scalar, 2> update_gravity(const Vec3& f_body, const Vec3& a_nav, Scalar sigma = Scalar(0));

  /// The same at their own time (Epoch): GPS position with a vertical sigma of its own (<= 0:
  /// sigma's), a GPS fix of position and velocity in one 6-row update (gate_gps_fix; sigmas <= 0: the
  /// configured ones), yaw and the magnetometer's heading. Status as the present-time updates, and
  /// bad_dt for a tau that is negative, not finite, or set before the first propagation.
  UpdateResult<Scalar, 3> update_gps_position(const Epoch& at, const Vec3& p_antenna, Scalar sigma,
                                              Scalar sigma_down);
  UpdateResult<Scalar, 6> update_gps_fix(const Epoch& at, const Vec3& p_antenna, const Vec3& v_antenna,
                                         Scalar sigma, Scalar sigma_down, Scalar sigma_velocity);
  UpdateResult<Scalar, 1> update_yaw(const Epoch& at, Scalar yaw, Scalar sigma);
  UpdateResult<Scalar, 1> update_field_heading(const Epoch& at, const Vec3& m_body, const Vec3& m_ref, Scalar sigma);
  UpdateResult<Scalar, 2> update_gravity(const Epoch& at, const Vec3& f_body, const Vec3& a_nav, Scalar sigma);

  /// A generic linear update of the error state: residual = H x + noise(R), at the present time or,
  /// through at.tau, at an earlier one (eq. I21).
  template <int M>
  UpdateResult<Scalar, M> update(const Eigen::Matrix<Scalar, M, 1>& residual, const ins::Jacobian<Scalar, M>& H,
                                 const Eigen::Matrix<Scalar, M, M>& R, Scalar gate, UpdateCounters& counter,
                                 const Epoch* at = nullptr);

  // ---- accessors ----------------------------------------------------------------------------

  const State& state() const { return x_; }
  const Mat15& covariance() const { return P_; }
  /// Bias-corrected body rate (inertial) at the last step, rad/s.
  const Vec3& rate() const { return last_rate_; }
  bool initialised() const { return initialised_; }
  const InsCounters& counters() const { return counters_; }
  const Config& config() const { return config_; }
  /// The configuration's gravity and Earth rate (eqs. I1-I4) from config().nav: a step builds it
  /// once (not kept: the Cortex-M4F firmware has no 28 B of RAM to spare).
  ins::NavConstants<Scalar> earth() const { return ins::NavConstants<Scalar>(config_.nav); }
  Status config_status() const { return config_status_; }
  Status set_config(const Config& c) {
    if (const Status s = validate(c); s != Status::ok) return s;
    config_ = c;
    config_status_ = Status::ok;
    return Status::ok;
  }
  /// The configured start covariance (diagonal).
  Mat15 initial_covariance() const;

  /// Noise figures finite and positive (the random walks may be 0), limits finite, positive and
  /// ordered, gates not NaN, lever arm finite, latitude within +-90 deg.
  static Status validate(const Config& c);


 private:
  template <int M>
  static UpdateResult<Scalar, M> invalid(UpdateResult<Scalar, M> r, Status s, UpdateCounters& counter) {
    r.status = s;
    ++counter.invalid;
    return r;
  }

  /// A vector model's residual and H (attitude columns) through update().
  template <int M>
  UpdateResult<Scalar, M> update_vector(const VectorObservation<Scalar, M>& o, Scalar sigma, Scalar gate,
                                        UpdateCounters& counter, const Epoch& at);

  /// The IMU's noise densities from the settings (eq. I14's inputs).
  ins::ImuNoise<Scalar> imu_noise() const {
    ins::ImuNoise<Scalar> n;
    n.sigma_r = config_.sigma_r;
    n.sigma_w = config_.sigma_w;
    n.sigma_q = config_.sigma_q;
    n.sigma_ab = config_.sigma_accel_bias;
    return n;
  }

  /// Eq. I21: the prior at a late measurement's time, P_s = Phi^-1 (P - Q_d) Phi^-T over tau with the
  /// last step's rate and force (lin) from the attitude and position recorded at that time.
  Mat15 late_prior(const Epoch& at, ins::StepLinearisation<Scalar>& lin) const;
  /// Eq. I21: a late update's covariance P and correction dx carried forward over tau, with Phi'
  /// from the corrected attitude.
  void carry_forward(const Epoch& at, ins::StepLinearisation<Scalar>& lin, Mat15& P, Vec15& dx) const;

  /// Injects an estimated error dx into the nominal state (q = dq(dtheta) (x) q_hat, the rest added).
  State injected(const Vec15& dx) const;

  Config config_;
  Status config_status_ = Status::ok;
  State x_;
  Mat15 P_ = Mat15::Identity();
  GyroIntegrator<Scalar> gyro_;
  Vec3 prev_dtheta_ = Vec3::Zero(), prev_dv_ = Vec3::Zero();
  bool have_prev_ = false;
  Vec3 last_rate_ = Vec3::Zero();
  ins::StepLinearisation<Scalar> last_lin_;  // the last step's rate and force (late updates, eq. I21)
  bool have_lin_ = false;
  bool initialised_ = false;
  InsCounters counters_;
};

// ---- definitions ----------------------------------------------------------------------------

template <typename Scalar>
Status InsFilter<Scalar>::validate(const Config& c) {
  const auto pos = [](Scalar x) { return x > Scalar(0) && std::isfinite(x); };
  const auto nonneg = [](Scalar x) { return x >= Scalar(0) && std::isfinite(x); };
  if (!(pos(c.sigma_r) && nonneg(c.sigma_w) && pos(c.sigma_q) && nonneg(c.sigma_accel_bias) &&
        pos(c.sigma_gps_position) && pos(c.sigma_gps_velocity) && pos(c.sigma_heading) && pos(c.sigma_gravity) &&
        pos(c.sigma_field) && is_finite(c.lever_arm) && !std::isnan(c.gate_gps_position) &&
        !std::isnan(c.gate_gps_velocity) && !std::isnan(c.gate_gps_fix) && !std::isnan(c.gate_heading) && !std::isnan(c.gate_gravity) &&
        !std::isnan(c.gate_field) && pos(c.initial_sigma_attitude) && pos(c.initial_sigma_velocity) &&
        pos(c.initial_sigma_position) && pos(c.initial_sigma_gyro_bias) && pos(c.initial_sigma_accel_bias) &&
        std::isfinite(c.nav.latitude) && std::fabs(c.nav.latitude) <= Scalar(pi / 2) && std::isfinite(c.nav.height) &&
        nonneg(c.nav.flat_gravity) &&
        pos(c.min_dt) && pos(c.max_dt) && c.max_dt > c.min_dt && pos(c.max_rate_norm) && pos(c.max_specific_force) &&
        pos(c.unit_tolerance) && pos(c.euler_singularity_margin) && c.euler_singularity_margin < Scalar(pi / 2) &&
        pos(c.min_field_ratio) && c.min_field_ratio < Scalar(1) && pos(c.min_specific_force)))
    return Status::bad_noise;
  return Status::ok;
}

template <typename Scalar>
typename InsFilter<Scalar>::Mat15 InsFilter<Scalar>::initial_covariance() const {
  Vec15 d;
  const auto sq = [](Scalar s) { return s * s; };
  d << Vec3::Constant(sq(config_.initial_sigma_attitude)), Vec3::Constant(sq(config_.initial_sigma_velocity)),
      Vec3::Constant(sq(config_.initial_sigma_position)), Vec3::Constant(sq(config_.initial_sigma_gyro_bias)),
      Vec3::Constant(sq(config_.initial_sigma_accel_bias));
  return d.asDiagonal();
}

template <typename Scalar>
Status InsFilter<Scalar>::initialise(const State& x0) {
  return initialise(x0, initial_covariance());
}

template <typename Scalar>
Status InsFilter<Scalar>::initialise(const State& x0, const Mat15& P0) {
  if (config_status_ != Status::ok) return config_status_;
  if (!is_finite(x0.q.coeffs()) || !is_finite(x0.v) || !is_finite(x0.p) || !is_finite(x0.gyro_bias) ||
      !is_finite(x0.accel_bias) || !is_finite(P0))
    return Status::non_finite_input;
  if (std::fabs(x0.q.norm() - Scalar(1)) > config_.unit_tolerance) return Status::not_unit_quaternion;
  const Mat15 Ps = symmetric_part(P0);
  if (!positive_definite(Ps)) return Status::bad_covariance;
  x_ = x0;
  x_.q = x0.q.normalized().canonical();
  P_ = Ps;
  gyro_.reset();
  have_prev_ = false;
  prev_dtheta_.setZero();
  prev_dv_.setZero();
  last_rate_.setZero();
  have_lin_ = false;
  initialised_ = true;
  return Status::ok;
}

template <typename Scalar>
Status InsFilter<Scalar>::propagate(const Vec3& delta_theta, const Vec3& delta_v, Scalar dt) {
  const auto reject = [this](Status s) {
    ++counters_.rejected_propagations;
    return s;
  };
  if (!initialised_) return reject(Status::not_initialised);
  if (!std::isfinite(dt) || !(dt >= config_.min_dt) || !(dt <= config_.max_dt)) return reject(Status::bad_dt);
  if (!is_finite(delta_theta) || !is_finite(delta_v)) return reject(Status::non_finite_input);
  if (delta_theta.norm() > config_.max_rate_norm * dt) return reject(Status::rate_out_of_range);
  if (delta_v.norm() > config_.max_specific_force * dt) return reject(Status::specific_force_out_of_range);

  ins::StrapdownStep<Scalar> s;
  gyro_.from_increment(delta_theta, dt, x_.gyro_bias, s.w_start, s.w_end);
  s.dtheta = delta_theta - x_.gyro_bias * dt;
  s.dv = delta_v - x_.accel_bias * dt;
  s.dtheta_prev = have_prev_ ? prev_dtheta_ : Vec3::Zero();
  s.dv_prev = have_prev_ ? prev_dv_ : Vec3::Zero();
  s.dt = dt;

  ins::StepLinearisation<Scalar> lin;
  lin.R0 = x_.q.body_to_nav();
  lin.w = s.dtheta / dt;
  lin.f = s.dv / dt;
  const ins::NavConstants<Scalar> earth = this->earth();
  lin.earth_rate = earth.earth_rate();
  lin.gradient = earth.gravity_gradient(x_.p);
  lin.dt = dt;
  const RotationSeries<Scalar> rotation(lin.w, dt);
  const ins::InsTransition<Scalar> T = ins::ins_transition(lin, rotation);
  P_ = ins::propagate_covariance(T, P_, ins::ins_process_noise_blocks(lin, imu_noise(), rotation));  // eq. I13
  ins::propagate_nominal(x_, s, earth, lin.R0, T.tt);                           // eqs. 10, I5, I6
  prev_dtheta_ = s.dtheta;
  prev_dv_ = s.dv;
  have_prev_ = true;
  last_rate_ = lin.w;
  last_lin_ = lin;
  have_lin_ = true;
  ++counters_.propagations;
  return Status::ok;
}

template <typename Scalar>
template <int M>
UpdateResult<Scalar, M> InsFilter<Scalar>::update(const Eigen::Matrix<Scalar, M, 1>& residual,
                                                  const ins::Jacobian<Scalar, M>& H,
                                                  const Eigen::Matrix<Scalar, M, M>& R, Scalar gate,
                                                  UpdateCounters& counter, const Epoch* at) {
  using Gain = Eigen::Matrix<Scalar, ins::kStates, M>;
  UpdateResult<Scalar, M> r;
  r.innovation = residual;
  if (!initialised_) return invalid(r, Status::not_initialised, counter);
  if (!is_finite(residual) || !is_finite(H) || !is_finite(R)) return invalid(r, Status::non_finite_input, counter);
  const Scalar tau = at ? at->tau : Scalar(0);
  if (!std::isfinite(tau) || !(tau >= Scalar(0)) || (tau > Scalar(0) && !have_lin_))
    return invalid(r, Status::bad_dt, counter);
  // A late measurement (eq. I21): the prior at its time, P_s = Phi^-1 (P - Q_d) Phi^-T, Phi and Q_d
  // over tau with the last step's rate and force from the attitude and position at that time.
  const bool late = tau > Scalar(0);
  ins::StepLinearisation<Scalar> lin = last_lin_;
  const Mat15 prior = late ? late_prior(*at, lin) : P_;
  const Gain PHt = prior.lazyProduct(H.transpose());
  Cholesky<Scalar, M> chol;  // eq. I15
  if (const Status s = innovation_test(residual, H, PHt, R, gate, r, chol); s == Status::singular_innovation) {
    return invalid(r, s, counter);
  } else if (s == Status::rejected_by_gate) {
    r.status = s;
    ++counter.gated;
    return r;
  }
  // K = P H^T S^-1 = (S^-1 H P)^T (eq. I16), column by column (spd_solve.hpp).
  const Gain K = chol.solve(Eigen::Matrix<Scalar, M, ins::kStates>(PHt.transpose())).transpose();
  // Joseph form (eq. I17) by its rank-M factors (ins_covariance.hpp); a late one carried from its
  // time to the present (eqs. I13, I21).
  Mat15 P = ins::joseph_update(prior, K, H, R);
  Vec15 dx = K * residual;
  if (late) carry_forward(*at, lin, P, dx);
  const State x = injected(dx);  // eq. I18
  if (!is_finite(P) || !is_finite(x.q.coeffs()) || !is_finite(x.v) || !is_finite(x.p))
    return invalid(r, Status::non_finite_input, counter);
  x_ = x;
  P_ = P;
  ++counter.accepted;
  return r;
}

// The two halves of a late update that do not depend on the measurement's size, kept out of
// update<M> so that they are compiled once, not once per M.

template <typename Scalar>
typename InsFilter<Scalar>::Mat15 InsFilter<Scalar>::late_prior(const Epoch& at,
                                                               ins::StepLinearisation<Scalar>& lin) const {
  lin.R0 = at.x.q.body_to_nav();
  lin.gradient = earth().gravity_gradient(at.x.p);
  lin.dt = at.tau;
  const Eigen::PartialPivLU<Mat15> lu(ins::ins_transition(lin).dense());
  // Single precision (the firmware's) column by column, keeping the allocator out of its image;
  // double through Eigen's inverse(), as the results compared with the oracles were computed.
  Mat15 Phi_inv;
  if constexpr (std::is_same_v<Scalar, float>) Phi_inv = inverse_columns(lu);
  else Phi_inv = lu.inverse();
  const Mat15 Q = ins::ins_process_noise(lin, imu_noise());
  return symmetric_part(Mat15(Mat15(Phi_inv.lazyProduct(Mat15(P_ - Q))).lazyProduct(Phi_inv.transpose())));
}

template <typename Scalar>
void InsFilter<Scalar>::carry_forward(const Epoch& at, ins::StepLinearisation<Scalar>& lin, Mat15& P,
                                      Vec15& dx) const {
  // Forward from the corrected attitude, as the steps after an on-time update would have gone: the
  // prior came back along the uncorrected one, the path P was propagated on.
  lin.R0 = (Quat::from_rotation_vector(Vec3(dx.template segment<3>(ins::kAtt))) * at.x.q).body_to_nav();
  const RotationSeries<Scalar> rotation(lin.w, lin.dt);
  const ins::InsTransition<Scalar> T = ins::ins_transition(lin, rotation);
  P = ins::propagate_covariance(T, P, ins::ins_process_noise_blocks(lin, imu_noise(), rotation));
  dx = Vec15(T.dense().lazyProduct(dx));  // lazy: not the general matrix-vector kernel
}

template <typename Scalar>
typename InsFilter<Scalar>::State InsFilter<Scalar>::injected(const Vec15& dx) const {
  State x = x_;
  x.q = (Quat::from_rotation_vector(Vec3(dx.template segment<3>(ins::kAtt))) * x_.q).normalized().canonical();
  x.v += dx.template segment<3>(ins::kVel);
  x.p += dx.template segment<3>(ins::kPos);
  x.gyro_bias += dx.template segment<3>(ins::kGyroBias);
  x.accel_bias += dx.template segment<3>(ins::kAccelBias);
  return x;
}

// The present-time updates are the late ones at now() (tau = 0: update() takes no Phi).

template <typename Scalar>
UpdateResult<Scalar, 3> InsFilter<Scalar>::update_gps_position(const Vec3& p_antenna, Scalar sigma) {
  return update_gps_position(now(), p_antenna, sigma, sigma);
}

template <typename Scalar>
UpdateResult<Scalar, 3> InsFilter<Scalar>::update_gps_position(const Epoch& at, const Vec3& p_antenna, Scalar sigma,
                                                               Scalar sigma_down) {
  if (!initialised_) return invalid(UpdateResult<Scalar, 3>(), Status::not_initialised, counters_.gps_position);
  if (!is_finite(p_antenna) || !std::isfinite(sigma) || !std::isfinite(sigma_down))
    return invalid(UpdateResult<Scalar, 3>(), Status::non_finite_input, counters_.gps_position);
  const auto m = ins::gps_position_model(at.x, config_.lever_arm, p_antenna);
  const Scalar sh = sigma > Scalar(0) ? sigma : config_.sigma_gps_position;
  const Scalar sd = sigma_down > Scalar(0) ? sigma_down : sh;
  const Mat3 R = Vec3(sh * sh, sh * sh, sd * sd).asDiagonal();
  return update<3>(m.residual, m.H, R, config_.gate_gps_position, counters_.gps_position, &at);
}

template <typename Scalar>
UpdateResult<Scalar, 3> InsFilter<Scalar>::update_gps_velocity(const Vec3& v_antenna, Scalar sigma) {
  if (!initialised_) return invalid(UpdateResult<Scalar, 3>(), Status::not_initialised, counters_.gps_velocity);
  if (!is_finite(v_antenna) || !std::isfinite(sigma))
    return invalid(UpdateResult<Scalar, 3>(), Status::non_finite_input, counters_.gps_velocity);
  const auto m = ins::gps_velocity_model(x_, config_.lever_arm, last_rate_, v_antenna);
  const Scalar s = sigma > Scalar(0) ? sigma : config_.sigma_gps_velocity;
  return update<3>(m.residual, m.H, Mat3::Identity() * (s * s), config_.gate_gps_velocity, counters_.gps_velocity);
}

// Position and velocity rows stacked (I19a, I19b): one gate on their 6-dof NIS, counted on gps_position.
template <typename Scalar>
UpdateResult<Scalar, 6> InsFilter<Scalar>::update_gps_fix(const Epoch& at, const Vec3& p_antenna, const Vec3& v_antenna,
                                                          Scalar sigma, Scalar sigma_down, Scalar sigma_velocity) {
  using Mat6 = Eigen::Matrix<Scalar, 6, 6>;
  if (!initialised_) return invalid(UpdateResult<Scalar, 6>(), Status::not_initialised, counters_.gps_position);
  if (!is_finite(p_antenna) || !is_finite(v_antenna) || !std::isfinite(sigma) || !std::isfinite(sigma_down) ||
      !std::isfinite(sigma_velocity))
    return invalid(UpdateResult<Scalar, 6>(), Status::non_finite_input, counters_.gps_position);
  const auto mp = ins::gps_position_model(at.x, config_.lever_arm, p_antenna);
  const auto mv = ins::gps_velocity_model(at.x, config_.lever_arm, last_rate_, v_antenna);
  Eigen::Matrix<Scalar, 6, 1> residual;
  residual << mp.residual, mv.residual;
  ins::Jacobian<Scalar, 6> H;
  H << mp.H, mv.H;
  const Scalar sh = sigma > Scalar(0) ? sigma : config_.sigma_gps_position;
  const Scalar sd = sigma_down > Scalar(0) ? sigma_down : sh;
  const Scalar sv = sigma_velocity > Scalar(0) ? sigma_velocity : config_.sigma_gps_velocity;
  Eigen::Matrix<Scalar, 6, 1> d;
  d << sh * sh, sh * sh, sd * sd, sv * sv, sv * sv, sv * sv;
  return update<6>(residual, H, Mat6(d.asDiagonal()), config_.gate_gps_fix, counters_.gps_position, &at);
}

template <typename Scalar>
UpdateResult<Scalar, 1> InsFilter<Scalar>::update_yaw(Scalar yaw, Scalar sigma) {
  return update_yaw(now(), yaw, sigma);
}

template <typename Scalar>
UpdateResult<Scalar, 1> InsFilter<Scalar>::update_yaw(const Epoch& at, Scalar yaw, Scalar sigma) {
  if (!initialised_) return invalid(UpdateResult<Scalar, 1>(), Status::not_initialised, counters_.heading);
  if (!std::isfinite(yaw) || !std::isfinite(sigma))
    return invalid(UpdateResult<Scalar, 1>(), Status::non_finite_input, counters_.heading);
  const Mat3 Rb = at.x.q.body_to_nav();
  if (!(std::hypot(Rb(0, 0), Rb(1, 0)) > std::sin(config_.euler_singularity_margin)))
    return invalid(UpdateResult<Scalar, 1>(), Status::euler_singular, counters_.heading);
  const auto m = ins::yaw_model(at.x, yaw);
  const Scalar s = sigma > Scalar(0) ? sigma : config_.sigma_heading;
  return update<1>(m.residual, m.H, Eigen::Matrix<Scalar, 1, 1>::Constant(s * s), config_.gate_heading,
                   counters_.heading, &at);
}

template <typename Scalar>
template <int M>
UpdateResult<Scalar, M> InsFilter<Scalar>::update_vector(const VectorObservation<Scalar, M>& o, Scalar sigma,
                                                         Scalar gate, UpdateCounters& counter, const Epoch& at) {
  if (o.status != Status::ok) return invalid(UpdateResult<Scalar, M>(), o.status, counter);
  ins::Jacobian<Scalar, M> H = ins::Jacobian<Scalar, M>::Zero();
  H.template middleCols<3>(ins::kAtt) = o.H;
  const Scalar s = sigma * o.noise_scale;
  return update<M>(o.residual, H, Eigen::Matrix<Scalar, M, M>::Identity() * (s * s), gate, counter, &at);
}

template <typename Scalar>
UpdateResult<Scalar, 1> InsFilter<Scalar>::update_field_heading(const Vec3& m_body, const Vec3& m_ref, Scalar sigma) {
  return update_field_heading(now(), m_body, m_ref, sigma);
}

template <typename Scalar>
UpdateResult<Scalar, 1> InsFilter<Scalar>::update_field_heading(const Epoch& at, const Vec3& m_body, const Vec3& m_ref,
                                                                Scalar sigma) {
  if (!initialised_) return invalid(UpdateResult<Scalar, 1>(), Status::not_initialised, counters_.field);
  if (!is_finite(m_body) || !is_finite(m_ref) || !std::isfinite(sigma))
    return invalid(UpdateResult<Scalar, 1>(), Status::non_finite_input, counters_.field);
  auto o = heading_observation(at.x.q, m_body, m_ref, vector_sensor_min_fraction<Scalar>());
  if (o.status == Status::ok && !(m_body.norm() >= config_.min_field_ratio * m_ref.norm()))
    o.status = Status::degenerate_vector;
  return update_vector<1>(o, sigma > Scalar(0) ? sigma : config_.sigma_field, config_.gate_field, counters_.field, at);
}

template <typename Scalar>
UpdateResult<Scalar, 2> InsFilter<Scalar>::update_gravity(const Vec3& f_body, const Vec3& a_nav, Scalar sigma) {
  return update_gravity(now(), f_body, a_nav, sigma);
}

// The accelerometer's direction against f_n = a_nav - g_n(p) (eq. I19c), the attitude filter's model.
template <typename Scalar>
UpdateResult<Scalar, 2> InsFilter<Scalar>::update_gravity(const Epoch& at, const Vec3& f_body, const Vec3& a_nav,
                                                          Scalar sigma) {
  if (!initialised_) return invalid(UpdateResult<Scalar, 2>(), Status::not_initialised, counters_.gravity);
  if (!is_finite(f_body) || !is_finite(a_nav) || !std::isfinite(sigma))
    return invalid(UpdateResult<Scalar, 2>(), Status::non_finite_input, counters_.gravity);
  const Vec3 f_nav = a_nav - earth().gravity(at.x.p);
  const auto o = direction_observation(at.x.q, f_nav, f_body, config_.min_specific_force, config_.min_specific_force);
  return update_vector<2>(o, sigma > Scalar(0) ? sigma : config_.sigma_gravity, config_.gate_gravity,
                          counters_.gravity, at);
}

#ifdef HELIEST_EXTERN_TEMPLATES
// Instantiated once, in the project's heliest_instances library (src/instances/).
extern template class InsFilter<float>;
extern template class InsFilter<double>;
#endif

}  // namespace heliest

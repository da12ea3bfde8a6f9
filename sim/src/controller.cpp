#include "heliest_sim/controller.hpp"

#include <algorithm>
#include <cmath>


namespace heliest_sim {

OutputReference SmoothStep::at(double t) const {
  OutputReference r;
  const double tau = duration > 0 ? std::clamp((t - t0) / duration, 0.0, 1.0) : (t >= t0 ? 1.0 : 0.0);
  const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  const bool moving = duration > 0 && tau > 0 && tau < 1;
  const double sd = moving ? 30 * tau * tau * (1 - tau) * (1 - tau) / duration : 0.0;
  const double sdd = moving ? 60 * tau * (1 - tau) * (1 - 2 * tau) / (duration * duration) : 0.0;
  const Vec4 dy = y1 - y0;
  r.y = y0 + s * dy;
  r.yd = sd * dy;
  r.ydd = sdd * dy;
  return r;
}

StateVector state_from_observed(const ObservedState& s) {
  RigidState r;
  r.q_nb = quaternion_from_euler(s.attitude);
  r.p_n = s.p_n;
  r.v_b = r.q_nb.toRotationMatrix().transpose() * s.v_n;
  r.w_b = s.w_b;
  return r.to_vector();
}

IoLinearisingController::IoLinearisingController(const Model& m, const ControllerGains& g) : m_(m), g_(g) {}

Vec4 IoLinearisingController::outputs(const ObservedState& s) {
  return {s.attitude.theta, s.attitude.phi, s.attitude.psi, -s.p_n.z()};
}

Vec4 IoLinearisingController::output_rates(const ObservedState& s) {
  const Vec3 er = euler_rates(s.attitude, s.w_b);
  return {er.y(), er.x(), er.z(), -s.v_n.z()};
}

Vec4 IoLinearisingController::output_accelerations(const ObservedState& s, const Controls& u) const {
  const StateVector x = state_from_observed(s);
  const StateVector dx = m_.derivative(x, u);
  const Vec3 w = s.w_b, wd = dx.segment<3>(10);
  const double sp = std::sin(s.attitude.phi), cp = std::cos(s.attitude.phi);
  const double ct = std::cos(s.attitude.theta), tt = std::tan(s.attitude.theta);
  const Vec3 er = euler_rates(s.attitude, w);
  const double phid = er.x(), thd = er.y();
  const double qs = w.y() * sp + w.z() * cp, qc = w.y() * cp - w.z() * sp;
  const double qsd = wd.y() * sp + wd.z() * cp;
  // Time derivatives of phid = p + qs tan(theta), thd = qc, psid = qs / cos(theta).
  const double phidd = wd.x() + qsd * tt + phid * qc * tt + thd * qs / (ct * ct);
  const double thdd = wd.y() * cp - wd.z() * sp - phid * qs;
  const double psidd = qsd / ct + phid * qc / ct + thd * qs * tt / ct;
  // a_n = C_nb (vdot_b + w x v_b), h = -down.
  const RigidState r = RigidState::from_vector(x);
  const Vec3 a_n = r.q_nb.toRotationMatrix() * (dx.segment<3>(3) + w.cross(r.v_b));
  return {thdd, phidd, psidd, -a_n.z()};
}

Controls IoLinearisingController::update(const ObservedState& s, const OutputReference& ref,
                                         const Controls& u_prev) {
  Vec4 e = ref.y - outputs(s);
  e(2) = heliest::wrap_pi(e(2));
  const Vec4 ed = ref.yd - output_rates(s);
  const Vec4 kp = g_.omega.cwiseProduct(g_.omega);
  const Vec4 kd = 2.0 * g_.zeta.cwiseProduct(g_.omega);
  const Vec4 v = ref.ydd + kd.cwiseProduct(ed) + kp.cwiseProduct(e);
  const Vec4 f0 = output_accelerations(s, u_prev);
  if (since_jacobian_ < 0 || since_jacobian_ + 1 >= std::max(1, g_.jacobian_every)) {
    Eigen::Matrix4d g;
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-4;
      Controls up = u_prev, um = u_prev;
      up(k) += h;
      um(k) -= h;
      g.col(k) = (output_accelerations(s, up) - output_accelerations(s, um)) / (2 * h);
    }
    g_lu_.compute(g);
    since_jacobian_ = 0;
  } else {
    ++since_jacobian_;
  }
  Controls u = u_prev + g_lu_.solve(v - f0);
  if (!u.allFinite()) u = u_prev;
  return m_.clamp(u);
}

}  // namespace heliest_sim

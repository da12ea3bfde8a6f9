#include "heliest_sim/rigid_body.hpp"

#include <algorithm>
#include <cmath>

namespace heliest_sim {

StateVector RigidState::to_vector() const {
  StateVector x;
  x.segment<3>(0) = p_n;
  x.segment<3>(3) = v_b;
  x(6) = q_nb.w();
  x(7) = q_nb.x();
  x(8) = q_nb.y();
  x(9) = q_nb.z();
  x.segment<3>(10) = w_b;
  return x;
}

RigidState RigidState::from_vector(const StateVector& x) {
  RigidState s;
  s.p_n = x.segment<3>(0);
  s.v_b = x.segment<3>(3);
  s.q_nb = Eigen::Quaterniond(x(6), x(7), x(8), x(9));
  s.w_b = x.segment<3>(10);
  return s;
}

Eigen::Quaterniond quaternion_from_euler(const Euler& e) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(e.psi, Vec3::UnitZ()) *
                            Eigen::AngleAxisd(e.theta, Vec3::UnitY()) *
                            Eigen::AngleAxisd(e.phi, Vec3::UnitX()));
}

Euler euler_from_quaternion(const Eigen::Quaterniond& q_in) {
  const Mat3 c = q_in.normalized().toRotationMatrix();  // C_nb
  Euler e;
  e.theta = std::asin(std::clamp(-c(2, 0), -1.0, 1.0));
  e.phi = std::atan2(c(2, 1), c(2, 2));
  e.psi = std::atan2(c(1, 0), c(0, 0));
  return e;
}

Vec3 euler_rates(const Euler& e, const Vec3& w) {
  const double sp = std::sin(e.phi), cp = std::cos(e.phi);
  const double ct = std::cos(e.theta), tt = std::tan(e.theta);
  return {w.x() + (w.y() * sp + w.z() * cp) * tt, w.y() * cp - w.z() * sp, (w.y() * sp + w.z() * cp) / ct};
}

StateVector rigid_body_derivative(const StateVector& x, const MassProperties& mp, const Vec3& f_b,
                                  const Vec3& m_b, double gravity) {
  const Eigen::Quaterniond q(x(6), x(7), x(8), x(9));
  const Vec3 v = x.segment<3>(3);
  const Vec3 w = x.segment<3>(10);
  const Mat3 c_nb = q.toRotationMatrix();  // unit by construction up to RK4 drift; renormalised per step
  StateVector dx;
  dx.segment<3>(0) = c_nb * v;
  // C_bn (0, 0, g): C_nb's bottom row times g.
  dx.segment<3>(3) = f_b / mp.mass + c_nb.row(2).transpose() * gravity - w.cross(v);
  // qdot = 1/2 q (x) [0, w] (Hamilton product, body rate on the right).
  const Eigen::Quaterniond wq(0.0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qd = q * wq;
  dx(6) = 0.5 * qd.w();
  dx(7) = 0.5 * qd.x();
  dx(8) = 0.5 * qd.y();
  dx(9) = 0.5 * qd.z();
  dx.segment<3>(10) = mp.inertia_inv * (m_b - w.cross(mp.inertia * w));
  return dx;
}

double rotational_energy(const RigidState& s, const Mat3& inertia) {
  return 0.5 * s.w_b.dot(inertia * s.w_b);
}

Vec3 angular_momentum_nav(const RigidState& s, const Mat3& inertia) {
  return s.q_nb.normalized().toRotationMatrix() * (inertia * s.w_b);
}

}  // namespace heliest_sim

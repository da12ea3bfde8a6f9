#pragma once
// Alignment of the coupled filter (docs/ins.md, section 8): the whole attitude from two directions
// known in both frames, by TRIAD (Black 1964; Shuster and Oh 1981).
//
// The first pair is trusted exactly, the second fixes the rotation about it:
//   t1 = r1 / |r1|, t2 = r1 x r2 / |r1 x r2|, t3 = t1 x t2   (navigation frame)
//   s1 = b1 / |b1|, s2 = b1 x b2 / |b1 x b2|, s3 = s1 x s2   (body axes)
//   C(q) = [s1 s2 s3] [t1 t2 t3]^T                                                           (I20)
// At rest the first pair is the specific force, b1 = the accelerometers' mean and r1 = -g_n; in
// flight r1 = a_nav - g_n with a_nav the acceleration GPS velocities show over the same interval
// (the tilt is then right whatever the vehicle does). The second pair is the magnetometer's mean
// against the reference field. No Euler angles: nothing is singular at pitch +-90 deg.

#include <cmath>
#include <limits>

#include "heliest/common/finite.hpp"
#include "heliest/common/status.hpp"
#include "heliest/math/quaternion.hpp"
#include "heliest/math/types.hpp"

namespace heliest {
namespace ins {

/// Eq. I20. Status::ok; non_finite_input; degenerate_vector when a vector is zero or the two of a
/// frame are within min_angle (rad) of parallel (or antiparallel): the rotation about them is then
/// undetermined. q is written only when ok.
template <typename Scalar>
Status triad(const Vector3<Scalar>& r1, const Vector3<Scalar>& r2, const Vector3<Scalar>& b1, const Vector3<Scalar>& b2,
             Scalar min_angle, Quaternion<Scalar>& q) {
  using Vec3 = Vector3<Scalar>;
  if (!is_finite(r1) || !is_finite(r2) || !is_finite(b1) || !is_finite(b2) || !std::isfinite(min_angle))
    return Status::non_finite_input;
  const auto frame = [min_angle](const Vec3& a, const Vec3& b, Matrix3<Scalar>& T) {
    const Scalar na = a.norm(), nb = b.norm();
    if (!(na > std::numeric_limits<Scalar>::min()) || !(nb > std::numeric_limits<Scalar>::min())) return false;
    const Vec3 c = a.cross(b);
    if (!(c.norm() > std::sin(min_angle) * na * nb)) return false;
    T.col(0) = a / na;
    T.col(1) = c.normalized();
    T.col(2) = T.col(0).cross(T.col(1));
    return true;
  };
  Matrix3<Scalar> T, S;
  if (!frame(r1, r2, T) || !frame(b1, b2, S)) return Status::degenerate_vector;
  q = Quaternion<Scalar>::from_rotation_matrix(Matrix3<Scalar>(S * T.transpose()));
  return Status::ok;
}

/// At rest or in flight: the accelerometers' mean f_body against a_nav - g_n (a_nav zero at rest),
/// the magnetometer's mean m_body against the reference field m_ref.
template <typename Scalar>
Status align(const Vector3<Scalar>& f_body, const Vector3<Scalar>& a_nav, const Vector3<Scalar>& g_nav,
             const Vector3<Scalar>& m_body, const Vector3<Scalar>& m_ref, Scalar min_angle, Quaternion<Scalar>& q) {
  return triad(Vector3<Scalar>(a_nav - g_nav), m_ref, f_body, m_body, min_angle, q);
}

}  // namespace ins
}  // namespace heliest

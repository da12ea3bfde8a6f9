#pragma once
// The coupled filter as the Estimator's fusion sees it (docs/estimator.md, "Two modes"): InsFilter
// under the attitude filter's names for a sample taken when the estimate was q_at, so that one
// fusion path (order, staleness, stuck, gate, health) serves both modes. Each update is taken at the
// epoch set before it (the step history's record of the sample's time, and tau from then: eq. I21);
// q_at is that record's attitude. A copy is a whole filter: a failed sensor's probe is tested on one.

#include <cmath>

#include "heliest/common/constants.hpp"
#include "heliest/ins/ins_filter.hpp"

namespace heliest {

template <typename Scalar>
class CoupledAiding : public InsFilter<Scalar> {
 public:
  using Base = InsFilter<Scalar>;
  using Epoch = typename Base::Epoch;
  using Quat = Quaternion<Scalar>;
  using Vec3 = Vector3<Scalar>;

  explicit CoupledAiding(const typename Base::Config& c = typename Base::Config(), Scalar sigma_inclinometer = Scalar(0.01))
      : Base(c), sigma_inclinometer_(sigma_inclinometer) {}

  /// The epoch of the next update.
  void at(const Epoch& e) { epoch_ = e; }

  /// Inclinometers (an optional tilt aid): roll and pitch, the paper's model (the attitude's own
  /// angles, as the decoupled filter takes them), as the direction of gravity in body axes,
  /// f = C(q) (-g), through the accelerometer's direction model (eq. I19c).
  UpdateResult<Scalar, 2> update_inclinometers_at(const Quat&, Scalar roll, Scalar pitch, Scalar sigma = Scalar(0)) {
    const Scalar ct = std::cos(pitch);
    const Vec3 f_body = Vec3(std::sin(pitch), -std::sin(roll) * ct, -std::cos(roll) * ct) * Scalar(g0);
    return this->update_gravity(epoch_, f_body, Vec3::Zero(), sigma > Scalar(0) ? sigma : sigma_inclinometer_);
  }
  UpdateResult<Scalar, 1> update_compass_at(const Quat&, Scalar yaw, Scalar sigma = Scalar(0)) {
    return this->update_yaw(epoch_, yaw, sigma);
  }
  UpdateResult<Scalar, 2> update_gravity_at(const Quat&, const Vec3& f_body, const Vec3& a_nav, Scalar sigma) {
    return this->update_gravity(epoch_, f_body, a_nav, sigma);
  }
  UpdateResult<Scalar, 1> update_field_heading_at(const Quat&, const Vec3& m_body, const Vec3& m_ref, Scalar sigma) {
    return this->update_field_heading(epoch_, m_body, m_ref, sigma);
  }

 private:
  Epoch epoch_;
  Scalar sigma_inclinometer_;
};

}  // namespace heliest

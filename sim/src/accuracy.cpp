#include "heliest_sim/accuracy.hpp"

#include <cmath>

namespace heliest_sim {

void SourceErrors::add(const ObservedState& est, const Vec3* bias_est, const TruthSample& truth) {
  attitude.add(Vec3(heliest::wrap_pi(est.attitude.phi - truth.attitude.phi), est.attitude.theta - truth.attitude.theta,
                    heliest::wrap_pi(est.attitude.psi - truth.attitude.psi)));
  position.add(est.p_n - truth.p_n);
  velocity.add(est.v_n - truth.v_n);
  if (bias_est) gyro_bias.add(*bias_est - truth.gyro_bias);
}

}  // namespace heliest_sim

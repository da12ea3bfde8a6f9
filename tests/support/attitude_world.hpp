#pragma once
// A reference world for attitude-filter tests: smooth true body rates, the true attitude from a
// fine RK4 integration, a gyro with angle random walk sigma_r and rate random walk sigma_w, and
// attitude sensors with white noise. Independent of the filter's own propagation code.

#include <cmath>

#include "heliest/math/euler.hpp"
#include "heliest/math/skew.hpp"
#include "heliest/common/constants.hpp"
#include "support/rng.hpp"

namespace heliest::test {

struct AttitudeWorld {
  double sigma_r = 0.009 * heliest::deg, sigma_w = 0.0005012 * heliest::deg;
  double sigma_sensor = 0.01;
  Rng rng;
  double t = 0;
  Eigen::Vector4d q{0, 0, 0, 1};  // true JPL quaternion
  Eigen::Vector3d bias;           // true gyro bias

  AttitudeWorld(std::uint64_t seed, const Eigen::Vector3d& b0) : rng(seed), bias(b0) {}

  static Eigen::Vector3d rate(double t) {
    return {0.3 * std::sin(0.5 * t), 0.2 * std::cos(0.3 * t), 0.1 * std::sin(0.2 * t + 1.0)};
  }

  /// Advances the truth by dt and returns the gyro's delta-theta increment over it: the exact
  /// integral of w + b plus angle random walk (variance sigma_r^2 dt) and the bias's own drift.
  Eigen::Vector3d step(double dt, int substeps = 4) {
    const double h = dt / substeps;
    Eigen::Vector3d inc = Eigen::Vector3d::Zero();
    auto f = [](double tt, const Eigen::Vector4d& x) -> Eigen::Vector4d { return 0.5 * Omega(rate(tt)) * x; };
    for (int i = 0; i < substeps; ++i) {
      const double t0 = t + i * h;
      const Eigen::Vector4d k1 = f(t0, q), k2 = f(t0 + h / 2, q + h / 2 * k1), k3 = f(t0 + h / 2, q + h / 2 * k2),
                            k4 = f(t0 + h, q + h * k3);
      q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      inc += h / 6 * (rate(t0) + 4 * rate(t0 + h / 2) + rate(t0 + h));  // Simpson
    }
    q.normalize();
    t += dt;
    // Bias random walk over the interval: integral of b is b0 dt + the integrated walk (variance
    // sigma_w^2 dt^3 / 3, correlated with the end-point increment as the Brownian bridge says).
    const Eigen::Vector3d xi1 = rng.normal3(), xi2 = rng.normal3();
    const Eigen::Vector3d db = sigma_w * std::sqrt(dt) * xi1;
    const Eigen::Vector3d bias_integral =
        bias * dt + sigma_w * std::pow(dt, 1.5) * (xi1 / 2 + xi2 / std::sqrt(12.0));
    bias += db;
    return inc + bias_integral + sigma_r * std::sqrt(dt) * rng.normal3();
  }

  Quaternion<double> attitude() const { return Quaternion<double>(q); }
  Euler<double> euler() const { return euler_from_quaternion(attitude()); }
  double noisy(double angle) { return angle + sigma_sensor * rng.normal(); }
};

}  // namespace heliest::test

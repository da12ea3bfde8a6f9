// heliest-attitude-demo: the indirect attitude filter on synthetic data with the paper's noise
// figures (QRS11 gyro, 0.01 rad inclinometers and compass), against dead reckoning (gyros alone)
// and the raw attitude sensors. Prints an accuracy table.
//
//   heliest-attitude-demo [--seconds T] [--seed N] [--bias DEG_PER_S]   (--help: the options)

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <heliest/heliest.hpp>

#include "heliest_support/parse.hpp"
#include "heliest_support/rng.hpp"
#include "io/cli.hpp"  // the one command-line parse step of the programs

namespace {

constexpr double kDeg = heliest::deg;

// Manoeuvring body rates: a slow roll-pitch-yaw pattern like the paper's attitude commands.
Eigen::Vector3d true_rate(double t) {
  return {0.2 * std::sin(0.4 * t), 0.15 * std::sin(0.25 * t + 0.5), 0.1 * std::cos(0.1 * t)};
}

struct Rms {
  double sum = 0;
  long n = 0;
  void add(double e) { sum += e * e, ++n; }
  double value() const { return n ? std::sqrt(sum / n) : 0.0; }
};

}  // namespace

int main(int argc, char** argv) {
  double seconds = 600, bias_deg = 0.2;
  std::uint64_t seed = 1;
  CLI::App app("heliest-attitude-demo: the indirect attitude filter on synthetic data with the paper's noise\n"
               "figures, against dead reckoning and the raw attitude sensors (an accuracy table).",
               "heliest-attitude-demo");
  // Numbers through heliest_support::parse_finite (CLI11's own would take "nan" and "inf").
  auto finite = [&app](const char* flag, double& target, double lo, double hi, const char* unit, const char* help) {
    return app
        .add_option_function<std::string>(
            flag,
            [flag, &target, lo, hi](const std::string& v) {
              double x = 0;
              if (!heliest_support::parse_finite(v, x) || !(x > lo && x <= hi))
                throw CLI::ValidationError(std::string(flag) + ": '" + v + "' is not a number in (" +
                                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
              target = x;
            },
            help)
        ->type_name(unit);
  };
  finite("--seconds", seconds, 0.0, 1e7, "T", "simulated time, s (default 600)");
  finite("--bias", bias_deg, -1e3, 1e3, "DEG_PER_S", "initial gyro bias per axis, deg/s (default 0.2)");
  app.add_option_function<std::string>(
         "--seed",
         [&seed](const std::string& v) {
           if (!heliest_support::parse_u64(v, seed))
             throw CLI::ValidationError("--seed: '" + v + "' is not a non-negative integer");
         },
         "random seed (default 1)")
      ->type_name("N");
  if (const auto exit_status = heliest::io::parse_command_line(app, argc, argv)) return *exit_status;

  const double dt = 0.01, sr = 0.009 * kDeg, sw = 0.0005012 * kDeg, sigma = 0.01;
  heliest_support::Rng rng(seed);
  Eigen::Vector3d bias = Eigen::Vector3d::Constant(bias_deg * kDeg);

  heliest::AttitudeFilter<double> filter;
  heliest::Quaternion<double> truth, dead_reckoning;
  filter.initialise(truth);
  Eigen::Vector3d prev_meas = Eigen::Vector3d::Zero();
  Rms kf[3], dr[3], raw[3];
  const int steps = static_cast<int>(seconds / dt + 0.5);
  for (int k = 1; k <= steps; ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    // Truth: midpoint-rate exponential in 10 substeps (error far below the sensor noise).
    for (int j = 0; j < 10; ++j) {
      const double tm = t0 + (j + 0.5) * dt / 10;
      truth = heliest::Quaternion<double>(heliest::quaternion_exp_matrix<double>(true_rate(tm), dt / 10) * truth.coeffs())
                  .normalized();
    }
    for (int a = 0; a < 3; ++a) bias(a) += sw * std::sqrt(dt) * rng.normal();
    Eigen::Vector3d meas = true_rate(t1) + bias;
    for (int a = 0; a < 3; ++a) meas(a) += sr / std::sqrt(dt) * rng.normal();
    filter.propagate(meas, dt);
    dead_reckoning = heliest::propagate_quaternion(dead_reckoning, k == 1 ? meas : prev_meas, meas, dt);
    prev_meas = meas;
    if (k % 10 == 0) {  // 10 Hz inclinometers and compass
      const auto e = heliest::euler_from_quaternion(truth);
      const double phi = e.phi + sigma * rng.normal(), theta = e.theta + sigma * rng.normal(),
                   psi = heliest::wrap_pi(e.psi + sigma * rng.normal());
      filter.update_inclinometers(phi, theta);
      filter.update_compass(psi);
      const auto ek = filter.euler(), ed = heliest::euler_from_quaternion(dead_reckoning);
      const double truth_e[3] = {e.phi, e.theta, e.psi};
      const double kf_e[3] = {ek.phi, ek.theta, ek.psi}, dr_e[3] = {ed.phi, ed.theta, ed.psi},
                   raw_e[3] = {phi, theta, psi};
      for (int a = 0; a < 3; ++a) {
        kf[a].add(heliest::wrap_pi(kf_e[a] - truth_e[a]));
        dr[a].add(heliest::wrap_pi(dr_e[a] - truth_e[a]));
        raw[a].add(heliest::wrap_pi(raw_e[a] - truth_e[a]));
      }
    }
  }

  std::printf("heliest attitude filter on synthetic data: %.0f s, seed %llu, initial gyro bias %.2f deg/s\n", seconds,
              static_cast<unsigned long long>(seed), bias_deg);
  std::printf("gyro sigma_r %.4f deg/s/rtHz, sigma_w %.7f deg/s/rtHz/rts at 100 Hz; attitude sensors sigma %.2f rad at 10 Hz\n\n",
              sr / kDeg, sw / kDeg, sigma);
  std::printf("%-26s %12s %12s %12s\n", "RMS error (deg)", "roll phi", "pitch theta", "yaw psi");
  std::printf("%-26s %12.4f %12.4f %12.4f\n", "Kalman filter", kf[0].value() / kDeg, kf[1].value() / kDeg, kf[2].value() / kDeg);
  std::printf("%-26s %12.4f %12.4f %12.4f\n", "dead reckoning (gyros)", dr[0].value() / kDeg, dr[1].value() / kDeg, dr[2].value() / kDeg);
  std::printf("%-26s %12.4f %12.4f %12.4f\n", "raw sensors", raw[0].value() / kDeg, raw[1].value() / kDeg, raw[2].value() / kDeg);
  const Eigen::Vector3d be = (filter.bias() - bias) / kDeg;
  std::printf("\nfinal gyro bias error (deg/s): %.5f %.5f %.5f; updates rejected by the gates: %u\n", be.x(), be.y(), be.z(),
              filter.counters().inclinometer.gated + filter.counters().compass.gated);
  return 0;
}

// Rotor-harmonic vibration on the IMU (issue 16 part 4, vibration.hpp) against independent oracles:
// the exact increment against composite Simpson quadrature of the tone, and late in a long flight against
// the same integral in long double; the tone's frequency in the
// 100 Hz increments against the folding formula and its amplitude against the interval mean's
// attenuation |sin(pi f T) / (pi f T)|; and the estimator on the X-Cell with and without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "heliest_sim/cli.hpp"
#include "heliest_sim/scenario.hpp"
#include "heliest_sim/sensors.hpp"
#include "heliest_sim/vibration.hpp"

namespace heliest_sim {
namespace {

using heliest::pi;

RotorHarmonics rotor_of(Helicopter h) {
  const Model m = Model::of(h);
  return {m.main_rotor_speed(), m.main_rotor_blades()};
}

VibrationConfig on() {
  VibrationConfig c;
  c.enabled = true;
  return c;
}

// The exact integral over [t0, t1] against composite Simpson quadrature of vibration_at (2000
// panels of width h: its error is at most (h w)^4 / 180 (t1 - t0) times the amplitudes' sum, w the
// N/rev frequency), for intervals shorter and longer than a rotor revolution at both rotors.
TEST(Vibration, IncrementIsTheQuadratureOfTheTone) {
  const VibrationConfig c = on();
  for (Helicopter h : {Helicopter::kA109, Helicopter::kXCell60}) {
    const RotorHarmonics r = rotor_of(h);
    for (const auto& [t0, t1] : {std::pair{0.0, 0.01}, std::pair{0.123, 0.133}, std::pair{1.7, 1.95}, std::pair{3.0, 3.004}}) {
      const int n = 2000;
      const double step = (t1 - t0) / n;
      VibrationIncrement q;
      for (int i = 0; i <= n; ++i) {
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        const VibrationIncrement v = vibration_at(c, r, t0 + i * step);
        q.specific_force += w * step / 3 * v.specific_force;
        q.rate += w * step / 3 * v.rate;
      }
      const VibrationIncrement exact = vibration_integral(c, r, t0, t1);
      const double hw = step * r.blades * r.omega, simpson = std::pow(hw, 4) / 180 * (t1 - t0);
      const double bound_f = simpson * (c.once.specific_force.sum() + c.blade.specific_force.sum()) + 1e-15;
      const double bound_w = simpson * (c.once.rate.sum() + c.blade.rate.sum()) + 1e-16;
      EXPECT_LT((exact.specific_force - q.specific_force).cwiseAbs().maxCoeff(), bound_f) << to_string(h) << " " << t0;
      EXPECT_LT((exact.rate - q.rate).cwiseAbs().maxCoeff(), bound_w) << to_string(h) << " " << t0;
      EXPECT_GT(exact.specific_force.norm(), 0.0);
    }
  }
  // Off: nothing.
  EXPECT_EQ(vibration_integral(VibrationConfig{}, rotor_of(Helicopter::kXCell60), 0.0, 0.01).rate, Vec3::Zero());
}

// Late in a long flight and over short intervals, against the difference of cosines in long double
// (64-bit mantissa: at t = 4e4 s the phases, some 6e6 rad, are rounded to 4e-13 rad instead of 1e-9 in
// double). Each increment's error against the tone's amplitude times the interval is held to 1e-8: the
// double phase's own rounding (1e-9 rad) passes, where the difference of two double cosines is off by
// that rounding over the interval's phase, w dt (5e-7 of the amplitude at 10 us).
TEST(Vibration, IncrementsLateInALongFlightKeepTheirPrecision) {
  const VibrationConfig c = on();
  double worst = 0;
  for (Helicopter h : {Helicopter::kA109, Helicopter::kXCell60}) {
    const RotorHarmonics r = rotor_of(h);
    for (const double t0 : {4.0e4 + 0.0123, 4.0e4 + 7.5}) {
      for (const double dt : {1e-5, 1e-3, 1e-2}) {
        const double t1 = t0 + dt;
        const VibrationIncrement v = vibration_integral(c, r, t0, t1);
        // The oracle, by axis: both harmonics' integrals in long double.
        for (int i = 0; i < 3; ++i) {
          long double f = 0;
          double amplitude = 0;
          for (const auto& [hm, w] : {std::pair{c.once, r.omega}, std::pair{c.blade, r.blades * r.omega}}) {
            const long double lw = w, p = hm.phase(i);
            f += hm.specific_force(i) * (std::cos(lw * t0 + p) - std::cos(lw * t1 + p)) / lw;
            amplitude += std::fabs(hm.specific_force(i));
          }
          if (amplitude == 0) continue;  // an axis without a tone
          const double e = std::fabs(v.specific_force(i) - double(f)) / (amplitude * dt);
          EXPECT_LT(e, 1e-8) << to_string(h) << " t0 " << t0 << " dt " << dt << " axis " << i;
          worst = std::max(worst, e);
        }
      }
    }
  }
  std::printf("worst error %.3g of the amplitude times the interval (bound 1e-8)\n", worst);
}

// The IMU's 100 Hz increments of the N/rev tone alone (noise off, no motion): the periodogram's peak
// is at the folded frequency f_a = |f - f_s round(f / f_s)| (the X-Cell's 2/rev, 53.2 Hz, folds to
// 46.8 Hz; the A109's 4/rev, 25.7 Hz, is below the Nyquist frequency and stays), and the fitted
// amplitude at f_a is the tone's times the interval mean's |sin(pi f T) / (pi f T)|.
TEST(Vibration, NPerRevToneAliasesAsTheFoldingFormulaInThe100HzIncrements) {
  for (Helicopter h : {Helicopter::kA109, Helicopter::kXCell60}) {
    const RotorHarmonics r = rotor_of(h);
    SensorConfig sc;
    sc.sigma_r = sc.sigma_w = sc.sigma_q = 0;
    sc.vibration = on();
    sc.vibration.once = Harmonic{};
    sc.rotor = r;
    const double amplitude = sc.vibration.blade.specific_force.z();
    SensorSuite s(sc, 1);
    std::vector<double> t, y;
    std::vector<SensorSample> out;
    const double dt = 0.002;
    for (long k = 0; k <= 10000; ++k) {  // 20 s
      SensorTruth truth;
      truth.t = k * dt;
      out.clear();
      s.sample(truth, out);
      for (const SensorSample& smp : out)
        if (const auto* imu = std::get_if<ImuSample>(&smp)) {
          t.push_back(imu->t_valid - imu->dt / 2);  // the interval's middle
          y.push_back(imu->specific_force().z());
        }
    }
    const double fs = sc.imu_rate, f = r.blades * r.omega / (2 * pi), T = 1 / fs;
    const double folded = std::abs(f - fs * std::round(f / fs));
    const auto dft = [&](double fq) {
      std::complex<double> sum = 0;
      for (std::size_t i = 0; i < t.size(); ++i) sum += y[i] * std::polar(1.0, -2 * pi * fq * t[i]);
      return 2.0 * sum / static_cast<double>(t.size());
    };
    double best = 0, peak = 0;
    for (double fq = 0.5; fq < fs / 2; fq += 0.005) {
      const double a = std::abs(dft(fq));
      if (a > peak) peak = a, best = fq;
    }
    const double sinc = std::abs(std::sin(pi * f * T) / (pi * f * T));
    std::printf("%s: N/rev %.3f Hz, folding formula %.3f Hz, periodogram peak %.3f Hz, amplitude %.4f (tone %.4f x "
                "sinc %.4f = %.4f) m/s^2\n",
                to_string(h), f, folded, best, std::abs(dft(folded)), amplitude, sinc, amplitude * sinc);
    EXPECT_NEAR(best, folded, 0.01) << to_string(h);  // the scan's step, against a 0.05 Hz resolution
    EXPECT_NEAR(std::abs(dft(folded)), amplitude * sinc, 0.005 * amplitude) << to_string(h);
  }
}

// The estimator on the X-Cell (its steps at 10 / -10 deg, estimator in the loop, seed 1) with and
// without the vibration: the filter's attitude RMS stays within the estimator loop's bound (0.35 deg
// per axis) and within 10 % of the run without; docs/simulator.md gives the numbers.
TEST(Vibration, EstimatorOnTheXCellWithAndWithoutVibration) {
  const Model m = Model::of(Helicopter::kXCell60);
  Vec3 rms[2];
  double max_rate_change = 0;
  std::vector<Vec3> rates[2];
  for (int with = 0; with < 2; ++with) {
    ScenarioConfig c;
    c.theta_cmd = 10 * heliest::deg;
    c.phi_cmd = -10 * heliest::deg;
    c.feedback = FeedbackSource::kEstimator;
    c.sensors.vibration.enabled = with == 1;
    ScenarioRunner r(m, c);
    r.on_sample([&](const SensorSample& s) {
      if (const auto* imu = std::get_if<ImuSample>(&s)) rates[with].push_back(imu->rate());
    });
    const RunSummary s = r.run();
    ASSERT_TRUE(s.ok) << s.message;
    rms[with] = s.accuracy.filter.attitude.rms() / heliest::deg;
    std::printf("X-Cell, estimator in the loop, %s vibration: filter attitude RMS %.4f %.4f %.4f deg (phi, theta, psi)\n",
                with ? "with" : "without", rms[with].x(), rms[with].y(), rms[with].z());
  }
  ASSERT_EQ(rates[0].size(), rates[1].size());
  for (std::size_t i = 0; i < rates[0].size(); ++i)
    max_rate_change = std::max(max_rate_change, (rates[1][i] - rates[0][i]).cwiseAbs().maxCoeff());
  EXPECT_GT(max_rate_change, 0.1 * heliest::deg);  // the vibration reached the gyros
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(rms[1](i), 0.35) << i;
    EXPECT_NEAR(rms[1](i), rms[0](i), 0.1 * rms[0](i)) << i;
  }
}

TEST(Vibration, HeliestSimTakesItsSettings) {
  CliOptions o;
  std::string err;
  EXPECT_FALSE(o.scenario.sensors.vibration.enabled);  // off by default
  ASSERT_TRUE(parse_cli({"--vibration", "--vibration-nrev-accel", "0,0,1", "--vibration-1rev-rate", "1,2,3"}, o, err))
      << err;
  EXPECT_TRUE(o.scenario.sensors.vibration.enabled);
  EXPECT_EQ(o.scenario.sensors.vibration.blade.specific_force, Vec3(0, 0, 1));
  EXPECT_NEAR(o.scenario.sensors.vibration.once.rate.z(), 3 * heliest::deg, 1e-15);
}

}  // namespace
}  // namespace heliest_sim

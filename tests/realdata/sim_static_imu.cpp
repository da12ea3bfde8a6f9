// A static IMU record from the simulator's own sensor model (heliest_sim::SensorSuite), written as
// sensor CSV version 2: the test data of tools/heliest-allan, with intensities known exactly.
//   sim_static_imu OUT.csv SECONDS RATE_HZ SIGMA_R SIGMA_W SIGMA_Q SEED [imu|imu_rate]
// The vehicle is level and at rest: the IMU measures zero rate plus the gyro errors and a specific
// force of (0, 0, -g0) plus the accelerometer noise. Time stamps start at 1e9 us (not 0), as a
// log's boot clock would.
#include <cstdint>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "heliest/common/constants.hpp"
#include "heliest/common/time.hpp"
#include "heliest_support/parse.hpp"
#include "heliest_sim/sensors.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "sim_static_imu: %s\nusage: sim_static_imu OUT.csv SECONDS RATE_HZ SIGMA_R SIGMA_W SIGMA_Q SEED "
               "[imu|imu_rate]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 8 && argc != 9) return usage("wrong number of arguments");
  double seconds = 0, rate = 0, sigma_r = 0, sigma_w = 0, sigma_q = 0;
  std::uint64_t seed = 0;
  const char* names[] = {"SECONDS", "RATE_HZ", "SIGMA_R", "SIGMA_W", "SIGMA_Q"};
  double* values[] = {&seconds, &rate, &sigma_r, &sigma_w, &sigma_q};
  for (int i = 0; i < 5; ++i) {
    if (!heliest_support::parse_finite(argv[2 + i], *values[i]) || *values[i] < 0) {
      return usage((std::string(names[i]) + ": not a non-negative number: '" + argv[2 + i] + "'").c_str());
    }
  }
  if (!heliest_support::parse_u64(argv[7], seed)) return usage("SEED: not a non-negative integer");
  if (rate <= 0 || seconds * rate < 2) return usage("need RATE_HZ > 0 and at least two samples");
  const std::string kind = argc == 9 ? argv[8] : "imu";
  if (kind != "imu" && kind != "imu_rate") return usage("the kind is imu or imu_rate");

  heliest_sim::SensorConfig c;
  c.imu_rate = rate;
  c.inclinometer_rate = c.compass_rate = c.gps_rate = 0;  // the IMU only
  c.sigma_r = sigma_r;
  c.sigma_w = sigma_w;
  c.sigma_q = sigma_q;
  heliest_sim::SensorSuite suite(c, seed);

  std::FILE* f = std::fopen(argv[1], "w");
  if (!f) return usage("cannot open the output file");
  std::fprintf(f, "# heliest-sensor-csv 2\n# static IMU from heliest_sim::SensorSuite: sigma_r %.9g rad/s/sqrt(Hz), "
                  "sigma_w %.9g rad/s/sqrt(s), sigma_q %.9g m/s/sqrt(s), %g Hz, seed %llu\n",
               sigma_r, sigma_w, sigma_q, rate, static_cast<unsigned long long>(seed));
  if (kind == "imu") {
    std::fprintf(f, "time_us,kind,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps\n");
  } else {
    std::fprintf(f, "time_us,kind,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2\n");
  }
  const heliest::TimeUs t0 = 1000000000;
  const long n = static_cast<long>(seconds * rate);
  std::vector<heliest_sim::SensorSample> out;
  heliest_sim::SensorTruth truth;
  truth.specific_force = heliest_sim::Vec3(0, 0, -heliest::g0);
  for (long k = 0; k <= n; ++k) {
    truth.t = static_cast<double>(k) / rate;
    truth.int_specific_force = truth.specific_force * truth.t;
    out.clear();
    suite.sample(truth, out);
    for (const auto& s : out) {
      const auto* imu = std::get_if<heliest_sim::ImuSample>(&s);
      if (!imu) continue;
      const heliest::TimeUs t = t0 + heliest::from_seconds(imu->t_valid);
      if (kind == "imu") {
        const auto& a = imu->delta_theta;
        const auto& v = imu->delta_velocity;
        std::fprintf(f, "%lld,imu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", static_cast<long long>(t), imu->dt,
                     a.x(), a.y(), a.z(), v.x(), v.y(), v.z());
      } else {
        const auto w = imu->rate();
        const auto fs = imu->specific_force();
        std::fprintf(f, "%lld,imu_rate,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", static_cast<long long>(t), w.x(), w.y(),
                     w.z(), fs.x(), fs.y(), fs.z());
      }
    }
  }
  return std::fclose(f) == 0 ? 0 : usage("write error");
}

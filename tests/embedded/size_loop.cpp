// The size image's application loop: the firmware's calls as flight code makes them, on inputs the
// compiler cannot see (so that it folds neither the estimator nor either filter mode away).

#include <cstdint>

#include "firmware.h"

extern "C" void firmware_main();
extern "C" void Default_Handler();

// A stand-in for the IMU driver and the board's settings: volatile, so the compiler cannot fold the
// estimator away, nor either filter mode.
volatile heliest_fw_input sample;
volatile float sink;
volatile std::uint8_t filter_mode;

// The application loop (not main(): ISO C++ forbids calling main, and -Wpedantic says so).
extern "C" void firmware_main() {
  const float q0[4] = {0.f, 0.f, 0.f, 1.f}, r0[3] = {0.f, 0.f, -10.f};
  if (heliest_fw_init_mode(q0, r0, filter_mode, 0.8f, 100.f) != 0) Default_Handler();
  for (std::uint32_t k = 0;; ++k) {
    heliest_fw_input in;
    for (int i = 0; i < 3; ++i) {
      in.delta_theta[i] = sample.delta_theta[i];
      in.delta_velocity[i] = sample.delta_velocity[i];
      in.gps_ned[i] = sample.gps_ned[i];
      in.gps_velocity_ned[i] = sample.gps_velocity_ned[i];
    }
    in.gps_velocity_sigma = sample.gps_velocity_sigma;
    in.gps_time_us = sample.gps_time_us;
    in.dt = sample.dt;
    in.roll = sample.roll;
    in.pitch = sample.pitch;
    in.yaw = sample.yaw;
    in.has_inclinometers = (k % 10) == 0;
    in.has_compass = (k % 10) == 5;
    in.has_gps = (k % 100) == 0;
    in.has_gps_velocity = in.has_gps;
    heliest_fw_output out;
    heliest_fw_step(&in, &out);
    sink = out.position[0] + out.quaternion[3];
  }
}

// Minimal Cortex-M4F start-up for the size test: vector table, .data/.bss set-up, FPU on, the loop.
// A real board adds its clocks and interrupts; nothing here affects the estimator's size.

#include <cstdint>

#include "firmware.h"

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])(), (*__init_array_end[])();
void Reset_Handler();
void Default_Handler();
void firmware_main();
}

// No errno on this target (-fno-math-errno); what of libm still sets it (fmodf's wrapper) writes
// here rather than into newlib's reentrancy structure (100 B of .data).
extern "C" int* __errno() {
  static int error;
  return &error;
}

extern "C" void Default_Handler() {
  for (;;) {
  }
}

// Initial stack pointer, then reset, NMI, hard fault, and the other system exceptions.
__attribute__((section(".isr_vector"), used)) void (*const vector_table[16])() = {
    reinterpret_cast<void (*)()>(&_estack), Reset_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, nullptr, nullptr, nullptr, nullptr,
    Default_Handler, Default_Handler, nullptr, Default_Handler, Default_Handler};

extern "C" void Reset_Handler() {
  // CP10 and CP11 full access (CPACR), before the first floating-point instruction.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  __asm volatile("dsb\n isb");
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  firmware_main();
  for (;;) {
  }
}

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

// The emulator image's program (issue 15 part 3): instructions per step of the firmware, counted
// under QEMU (machine mps2-an386, a Cortex-M4 with FPU) with -icount shift=7, printed through
// semihosting for icount_run.sh to check. Three runs over the same recorded hover (30 s, 100 Hz IMU,
// 10 Hz inclinometers and compass, 1 Hz GPS with some fixes late): AttitudeFilter<float> alone, then
// the firmware's Estimator (firmware.cpp, built as in the size image) in the decoupled mode, then
// in the coupled one. Every step is counted on its own; each run prints the mean, the worst step
// and the mean and worst by step kind, then what its estimate did against the hover's truth.
//
// The counter: SysTick on the processor clock, which QEMU's mps2 boards run at 25 MHz of virtual
// time (a tick is 40 ns). Under -icount shift=7 every instruction takes 2^7 = 128 ns, 3.2 ticks, so
// an interval of n instructions reads T ticks with |T - 3.2 n| < 1, and n = round(T / 3.2) exactly.
// The calibration proves it on loops of known length (2 n + 2 instructions), the printed figures'
// oracle. SysTick is 24 bits wide: an interval is right modulo 2^24 ticks (5.2 million
// instructions, 16 times the coupled mode's worst step); the 32-bit CMSDK dual timer at the same
// clock is read around SysTick's two reads, and a step where the two disagree (one that SysTick
// aliased) fails the run. The same timer gives each run's total, the inputs' making included.

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "firmware.h"
#include "heliest/attitude/attitude_filter.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/math/euler.hpp"

extern "C" void initialise_monitor_handles();
extern "C" void firmware_main();

// newlib's exit() runs __libc_fini_array, which ends in _fini (crti's, not linked: -nostartfiles).
extern "C" __attribute__((used)) void _fini() {}

namespace {

using Vec3 = heliest::Vector3<float>;
using Quat = heliest::Quaternion<float>;
using std::uint32_t;
using std::uint64_t;

// ---- The counters.

constexpr uint32_t syst_csr = 0xE000E010u, syst_rvr = 0xE000E014u, syst_cvr = 0xE000E018u;
// CMSDK APB dual timer, timer 1: load, value, control.
constexpr uint32_t dual_load = 0x40002000u, dual_value = 0x40002004u, dual_control = 0x40002008u;

volatile uint32_t& reg(uint32_t address) { return *reinterpret_cast<volatile uint32_t*>(address); }

void start_counters() {
  reg(syst_rvr) = 0xFFFFFFu;  // the largest reload: the counter runs through all 2^24 values
  reg(syst_cvr) = 0u;         // any write clears it
  reg(syst_csr) = 0x5u;       // enabled, on the processor clock, no interrupt
  reg(dual_load) = 0xFFFFFFFFu;
  reg(dual_control) = 0x82u;  // enabled, free-running, 32 bits, no prescaler, no interrupt
}

// Both count down.
inline uint32_t now() { return reg(syst_cvr); }
inline uint32_t now_wide() { return reg(dual_value); }

// Instructions between two readings: ticks / 3.2, rounded.
inline uint32_t instructions(uint32_t from, uint32_t to) { return (((from - to) & 0xFFFFFFu) * 5u + 8u) / 16u; }
inline uint64_t instructions_wide(uint32_t from, uint32_t to) { return (uint64_t(from - to) * 5u + 8u) / 16u; }

// A loop of known length between two SysTick readings: the first load, the mov, then n times subs
// and bne (the last bne falls through): 2 n + 2 instructions to the second load. Returns the
// SysTick count; *wide, the dual timer's over the same loop (its reads sit outside the SysTick pair,
// so its count is 2 n + 5: its first load, the SysTick loads and the two movs).
uint32_t measure_loop(uint32_t n, uint64_t* wide) {
  uint32_t a, b, c, d, k;
  __asm volatile(
      "ldr %2, [%6]\n\t"
      "ldr %0, [%5]\n\t"
      "mov %4, %7\n"
      "1:\n\t"
      "subs %4, %4, #1\n\t"
      "bne 1b\n\t"
      "ldr %1, [%5]\n\t"
      "mov %4, #0\n\t"
      "ldr %3, [%6]\n\t"
      : "=&r"(a), "=&r"(b), "=&r"(c), "=&r"(d), "=&r"(k)
      : "r"(syst_cvr), "r"(dual_value), "r"(n)
      : "cc", "memory");
  *wide = instructions_wide(c, d);
  return instructions(a, b);
}

// ---- The recorded hover: truth at any time, and the sensors' samples from it.

constexpr int steps = 3000;  // 30 s
constexpr float dt = 0.01f;
constexpr uint64_t dt_us = 10000;
constexpr float deg = float(heliest::pi / 180.0), two_pi = float(heliest::two_pi);

constexpr float latitude = 0.8f, height = 100.f;  // rad, m: the coupled mode's origin

struct Truth {
  heliest::Euler<float> e;
  Vec3 rate;  // rad/s, body, against inertial space (as gyros measure it)
  Vec3 r, v;  // m, m/s NED
  Vec3 f;     // m/s^2, specific force in body axes
};

// A hover with small motion: roll, pitch and yaw swing by a few degrees, the position by decimetres.
Truth truth(float t) {
  Truth x;
  const float w1 = two_pi * 0.2f, w2 = two_pi * 0.13f, w3 = two_pi * 0.05f;
  x.e.phi = 3.f * deg * std::sin(w1 * t);
  x.e.theta = 2.f * deg * std::sin(w2 * t + 1.f);
  x.e.psi = 30.f * deg + 10.f * deg * std::sin(w3 * t);
  const float phi_dot = 3.f * deg * w1 * std::cos(w1 * t), theta_dot = 2.f * deg * w2 * std::cos(w2 * t + 1.f),
              psi_dot = 10.f * deg * w3 * std::cos(w3 * t);
  const float sf = std::sin(x.e.phi), cf = std::cos(x.e.phi), st = std::sin(x.e.theta), ct = std::cos(x.e.theta);
  x.rate = Vec3(phi_dot - psi_dot * st, theta_dot * cf + psi_dot * sf * ct, -theta_dot * sf + psi_dot * cf * ct);
  const float a[3] = {0.5f, 0.3f, 0.2f}, w[3] = {two_pi * 0.1f, two_pi * 0.07f, two_pi * 0.15f};
  Vec3 acc;
  for (int i = 0; i < 3; ++i) {
    x.r(i) = a[i] * std::sin(w[i] * t);
    x.v(i) = a[i] * w[i] * std::cos(w[i] * t);
    acc(i) = -a[i] * w[i] * w[i] * std::sin(w[i] * t);
  }
  x.r(2) -= 10.f;
  const Vec3 f_nav = acc - Vec3(0.f, 0.f, float(heliest::g0));
  const heliest::Matrix3<float> C = heliest::quaternion_from_euler(x.e).rotation_matrix();  // navigation to body
  x.f = C * f_nav;
  // The gyros sense the Earth's rotation too, at the latitude the estimator is given (0.8 rad).
  x.rate += C * (7.292115e-5f * Vec3(std::cos(latitude), 0.f, -std::sin(latitude)));
  return x;
}

// Deterministic noise, uniform in [-a/2, a/2): the same sequence for every run.
struct Noise {
  uint32_t state = 12345u;
  float operator()(float a) {
    state = state * 1664525u + 1013904223u;
    return a * (float(state >> 8) * (1.f / 16777216.f) - 0.5f);
  }
};

// Steps by what they carry: IMU only, an attitude sensor, a GPS fix on time, a late fix.
enum Kind { imu_only, attitude_sensor, gps_fix, late_fix, kinds };
const char* const kind_name[kinds] = {"imu", "attitude", "gps", "late"};

// Fixes are taken at step 100 s + 32 of second s and arrive 0, 2, 9 or 26 steps later (s mod 4),
// never on an attitude sensor's step.
constexpr int fix_step = 32;
constexpr int fix_delay[4] = {0, 2, 9, 26};

uint64_t time_us(int k) { return uint64_t(k + 1) * dt_us; }

// Step k's input (the IMU over the 10 ms before its time) and its kind.
Kind sample(int k, Noise& noise, heliest_fw_input& in) {
  const Vec3 gyro_bias(0.002f, -0.001f, 0.0015f);
  in = heliest_fw_input{};
  in.time_us = time_us(k);
  in.dt = dt;
  const float t = float(in.time_us) * 1e-6f;
  const Truth mid = truth(t - dt / 2);
  for (int i = 0; i < 3; ++i) {
    in.delta_theta[i] = (mid.rate(i) + gyro_bias(i) + noise(0.002f)) * dt;
    in.delta_velocity[i] = (mid.f(i) + noise(0.05f)) * dt;
  }
  Kind kind = imu_only;
  const Truth now_truth = truth(t);
  if (k % 10 == 0) {
    in.has_inclinometers = 1;
    in.roll = now_truth.e.phi + noise(0.3f * deg);
    in.pitch = now_truth.e.theta + noise(0.3f * deg);
    kind = attitude_sensor;
  } else if (k % 10 == 5) {
    in.has_compass = 1;
    in.yaw = now_truth.e.psi + noise(0.5f * deg);
    kind = attitude_sensor;
  }
  const int second = k / 100, delay = fix_delay[second % 4];
  if (k % 100 == fix_step + delay) {
    const int tag = k - delay;
    const Truth fix = truth(float(time_us(tag)) * 1e-6f);
    in.has_gps = 1;
    in.gps_time_us = time_us(tag);
    in.has_gps_velocity = 1;
    in.gps_velocity_sigma = 0.1f;
    for (int i = 0; i < 3; ++i) {
      in.gps_ned[i] = fix.r(i) + noise(0.2f);  // 6 cm rms: the paper's GPS (sigma 7 cm)
      in.gps_velocity_ned[i] = fix.v(i) + noise(0.2f);
    }
    kind = delay == 0 ? gps_fix : late_fix;
  }
  return kind;
}

// ---- The runs.

struct Stats {
  uint64_t sum[kinds] = {};
  uint32_t count[kinds] = {}, worst[kinds] = {};
  int worst_step = -1;
  Kind worst_kind = imu_only;
  uint64_t run = 0;  // the whole run on the dual timer: the steps, the inputs' making, the checks
  // The estimate against the truth after the first 5 s: the largest attitude and position errors.
  float attitude_error = 0.f, position_error = 0.f;
  uint32_t not_ok = 0;  // steps whose status was not ok
  uint32_t flags = 0;   // the estimator's flags, any step's after the first 5 s
  uint32_t aliased = 0;  // steps whose SysTick count disagrees with the dual timer's
  bool finite = true;

  uint32_t worst_all = 0;

  void add(int k, Kind kind, uint32_t n) {
    sum[kind] += n;
    ++count[kind];
    if (n > worst[kind]) worst[kind] = n;
    if (n > worst_all) worst_all = n, worst_step = k, worst_kind = kind;
  }
};

uint32_t read_overhead;  // instructions of an empty measurement (its first read), subtracted

// Counts f(): SysTick read right before and right after, the dual timer around those reads. The two
// agree to within the reads between them for any interval that SysTick did not alias (one of more
// than 2^24 ticks); a step where they do not is counted in s.aliased (the run then fails).
template <typename F>
void count(Stats& s, int k, Kind kind, F&& f) {
  const uint32_t c = now_wide();
  const uint32_t a = now();
  f();
  const uint32_t b = now();
  const uint32_t d = now_wide();
  const uint32_t n = instructions(a, b) - read_overhead;
  const uint64_t wide = instructions_wide(c, d);
  if (wide < n || wide - n > 16u) ++s.aliased;
  s.add(k, kind, n);
}

void check(Stats& s, int k, const Quat& q, const Vec3* r) {
  if (!(q.norm() > 0.5f && q.norm() < 2.f)) s.finite = false;
  if (time_us(k) <= 5000000u) return;
  const Truth x = truth(float(time_us(k)) * 1e-6f);
  const float e = q.angle_to(heliest::quaternion_from_euler(x.e));
  if (!(e <= s.attitude_error)) s.attitude_error = e;  // NaN too
  if (r != nullptr) {
    const float d = (*r - x.r).norm();
    if (!(d <= s.position_error)) s.position_error = d;
  }
}

// AttitudeFilter alone: the gyro increment, then the step's inclinometers or compass.
__attribute__((noinline)) heliest::Status attitude_step(heliest::AttitudeFilter<float>& f, const heliest_fw_input& in) {
  heliest::Status s = f.propagate_increment(Vec3(in.delta_theta[0], in.delta_theta[1], in.delta_theta[2]), in.dt);
  if (in.has_inclinometers) {
    const auto r = f.update_inclinometers(in.roll, in.pitch);
    if (s == heliest::Status::ok) s = r.status;
  }
  if (in.has_compass) {
    const auto r = f.update_compass(in.yaw);
    if (s == heliest::Status::ok) s = r.status;
  }
  return s;
}

// The firmware's step as flight code calls it, from its own translation unit (without this, the
// link-time optimisation would inline it into the loop below, and the count's edges would blur).
__attribute__((noinline)) void estimator_step(const heliest_fw_input* in, heliest_fw_output* out) {
  heliest_fw_step(in, out);
}

Quat initial_attitude() { return heliest::quaternion_from_euler(truth(0.f).e); }

Stats run_attitude_filter() {
  Stats s;
  Noise noise;
  heliest::AttitudeFilter<float> f;
  if (f.initialise(initial_attitude()) != heliest::Status::ok) s.finite = false;
  const uint32_t begin = now_wide();
  for (int k = 0; k < steps; ++k) {
    heliest_fw_input in;
    Kind kind = sample(k, noise, in);
    if (kind != attitude_sensor) kind = imu_only;  // the attitude filter takes no fix
    heliest::Status st = heliest::Status::ok;
    count(s, k, kind, [&] { st = attitude_step(f, in); });
    if (st != heliest::Status::ok) ++s.not_ok;
    check(s, k, f.quaternion(), nullptr);
  }
  s.run = instructions_wide(begin, now_wide());
  return s;
}

Stats run_estimator(std::uint8_t mode, std::uint8_t* final_mode) {
  Stats s;
  Noise noise;
  const Quat q0 = initial_attitude();
  const Vec3 r0 = truth(0.f).r;
  const float q[4] = {q0[0], q0[1], q0[2], q0[3]}, r[3] = {r0(0), r0(1), r0(2)};
  if (heliest_fw_init_mode(q, r, mode, latitude, height) != 0) s.finite = false;
  heliest_fw_output out{};
  const uint32_t begin = now_wide();
  for (int k = 0; k < steps; ++k) {
    heliest_fw_input in;
    const Kind kind = sample(k, noise, in);
    count(s, k, kind, [&] { estimator_step(&in, &out); });
    if (out.status != 0) ++s.not_ok;
    if (time_us(k) > 5000000u) s.flags |= out.flags;  // after the start's timeouts: none
    const Vec3 position(out.position[0], out.position[1], out.position[2]);
    check(s, k, Quat(out.quaternion[0], out.quaternion[1], out.quaternion[2], out.quaternion[3]), &position);
  }
  s.run = instructions_wide(begin, now_wide());
  *final_mode = out.mode;
  return s;
}

unsigned long mean(uint64_t sum, uint32_t n) { return n == 0 ? 0ul : static_cast<unsigned long>((sum + n / 2) / n); }

void print(const char* filter, const Stats& s, int final_mode) {
  uint64_t sum = 0;
  uint32_t n = 0;
  for (int i = 0; i < kinds; ++i) sum += s.sum[i], n += s.count[i];
  std::printf("icount filter=%s steps=%lu mean=%lu worst=%lu worst_step=%d worst_kind=%s sum=%llu run=%llu", filter,
              static_cast<unsigned long>(n), mean(sum, n), static_cast<unsigned long>(s.worst_all), s.worst_step,
              kind_name[s.worst_kind], static_cast<unsigned long long>(sum), static_cast<unsigned long long>(s.run));
  for (int i = 0; i < kinds; ++i)
    std::printf(" %s=%lu/%lu/%lu", kind_name[i], static_cast<unsigned long>(s.count[i]), mean(s.sum[i], s.count[i]),
                static_cast<unsigned long>(s.worst[i]));
  // Errors in integer milli-degrees and millimetres (no float formatting needed).
  std::printf("\nicount check filter=%s finite=%d not_ok=%lu aliased=%lu flags=%lu mode=%d attitude_error_mdeg=%ld "
              "position_error_mm=%ld\n",
              filter, s.finite ? 1 : 0, static_cast<unsigned long>(s.not_ok), static_cast<unsigned long>(s.aliased),
              static_cast<unsigned long>(s.flags), final_mode,
              static_cast<long>(s.attitude_error / deg * 1000.f + 0.5f), static_cast<long>(s.position_error * 1000.f + 0.5f));
}

}  // namespace

extern "C" void firmware_main() {
  initialise_monitor_handles();
  start_counters();
  {
    const uint32_t a = now();
    const uint32_t b = now();
    read_overhead = instructions(a, b);
  }
  std::printf("icount machine=mps2-an386 shift=7 clock_hz=25000000 read_overhead=%lu\n",
              static_cast<unsigned long>(read_overhead));
  const uint32_t loops[] = {1u, 10u, 1000u, 100000u, 2000000u};
  for (const uint32_t n : loops) {
    uint64_t wide = 0;
    const uint32_t m = measure_loop(n, &wide);
    std::printf("icount calibration loop=%lu expected=%lu systick=%lu dual_expected=%lu dual=%llu\n",
                static_cast<unsigned long>(n), static_cast<unsigned long>(2 * n + 2), static_cast<unsigned long>(m),
                static_cast<unsigned long>(2 * n + 5), static_cast<unsigned long long>(wide));
  }
  std::uint8_t mode = 0;
  print("attitude", run_attitude_filter(), -1);
  Stats d = run_estimator(HELIEST_FW_DECOUPLED, &mode);
  print("decoupled", d, mode);
  Stats c = run_estimator(HELIEST_FW_COUPLED, &mode);
  print("coupled", c, mode);
  std::printf("icount end\n");
  std::fflush(stdout);
  std::exit(0);
}

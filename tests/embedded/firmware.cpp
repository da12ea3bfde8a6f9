// Firmware translation unit: the C API of firmware.h around heliest::Estimator<float>, built for a
// Cortex-M4F without exceptions, RTTI or heap.

#include "firmware.h"

#include <new>

#include "heliest/estimator/estimator.hpp"

// Eigen must not vectorise here (the M4 has no NEON) and must not reach assert(): NDEBUG is set by
// the build (it implies EIGEN_NO_DEBUG; assert would pull in newlib's fprintf).
#if defined(EIGEN_VECTORIZE) || !defined(EIGEN_NO_DEBUG)
#error "expected a scalar Eigen without debug checks"
#endif
#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "firmware must build with -fno-exceptions -fno-rtti"
#endif

namespace {

using Vec3 = heliest::Vector3<float>;
using Quat = heliest::Quaternion<float>;

std::uint8_t code(heliest::Status s) { return static_cast<std::uint8_t>(s); }

// The firmware's rings and history (Estimator's template parameters): step() runs once per pushed IMU
// sample, so the rings hold one sample each in use (the smallest ring is 2); the history covers the
// default max_latency_us (300 ms at 100 Hz: 31 steps).
using FirmwareEstimator = heliest::Estimator<float, 2, 2, 32>;

/// heliest::Estimator<float>: the paper's composition, its multi-rate loop and dead reckoning, in the
/// mode chosen at init.
class EstimatorBackend {
 public:
  explicit EstimatorBackend(const FirmwareEstimator::Config& c) : estimator_(c) {}

  std::uint8_t init(const Quat& q0, const Vec3& r0) { return code(estimator_.initialise(q0, r0)); }

  void step(const heliest_fw_input& in, heliest_fw_output& out) {
    const auto t = static_cast<heliest::TimeUs>(in.time_us);
    heliest::ImuSample<float> imu;
    imu.time_us = t;
    imu.dt = in.dt;
    imu.delta_theta = Vec3(in.delta_theta[0], in.delta_theta[1], in.delta_theta[2]);
    imu.delta_velocity = Vec3(in.delta_velocity[0], in.delta_velocity[1], in.delta_velocity[2]);
    estimator_.push(imu);
    if (in.has_inclinometers) estimator_.push(heliest::InclinometerSample<float>{t, in.roll, in.pitch});
    if (in.has_compass) estimator_.push(heliest::CompassSample<float>{t, in.yaw});
    if (in.has_gps) {
      heliest::GpsSample<float> gps;
      gps.time_us = in.gps_time_us != 0 ? static_cast<heliest::TimeUs>(in.gps_time_us) : t;
      gps.position = Vec3(in.gps_ned[0], in.gps_ned[1], in.gps_ned[2]);
      if (in.has_gps_velocity) {
        gps.velocity = Vec3(in.gps_velocity_ned[0], in.gps_velocity_ned[1], in.gps_velocity_ned[2]);
        gps.velocity_sigma = in.gps_velocity_sigma;
      }
      estimator_.push(gps);
    }
    const heliest::Estimate<float>& e = estimator_.step(t);
    for (int i = 0; i < 4; ++i) out.quaternion[i] = e.attitude[i];
    for (int i = 0; i < 3; ++i) {
      out.position[i] = e.position(i);
      out.velocity[i] = e.velocity(i);
    }
    out.flags = e.flags_now | e.flags_latched;
    out.mode = static_cast<std::uint8_t>(e.mode);
    out.status = code(e.imu.last);
  }

 private:
  FirmwareEstimator estimator_;
};

using Backend = EstimatorBackend;

// Static storage, constructed in heliest_fw_init (no static constructors to run at start-up).
alignas(Backend) unsigned char storage[sizeof(Backend)];
Backend* backend = nullptr;

}  // namespace

extern "C" std::uint8_t heliest_fw_init_mode(const float quaternion[4], const float position[3], std::uint8_t mode,
                                             float latitude, float height) {
  FirmwareEstimator::Config c;
  if (mode == HELIEST_FW_COUPLED) {
    c.filter = heliest::FilterMode::coupled;
#ifndef HELIEST_NO_COUPLED
    c.coupled.nav.latitude = latitude;
    c.coupled.nav.height = height;
#endif
  } else if (mode != HELIEST_FW_DECOUPLED) {
    c.filter = static_cast<heliest::FilterMode>(mode);  // refused by the config's validation
  }
  static_cast<void>(latitude), static_cast<void>(height);
  backend = new (storage) Backend(c);
  return backend->init(Quat(quaternion[0], quaternion[1], quaternion[2], quaternion[3]),
                       Vec3(position[0], position[1], position[2]));
}

extern "C" std::uint8_t heliest_fw_init(const float quaternion[4], const float position[3]) {
  return heliest_fw_init_mode(quaternion, position, HELIEST_FW_DECOUPLED, 0.f, 0.f);
}

extern "C" void heliest_fw_step(const heliest_fw_input* in, heliest_fw_output* out) {
  if (backend == nullptr || in == nullptr || out == nullptr) {
    if (out != nullptr) out->status = code(heliest::Status::not_initialised);
    return;
  }
  backend->step(*in, *out);
}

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

/// heliest::Estimator<float>: the paper's composition, its multi-rate loop and dead reckoning.
class EstimatorBackend {
 public:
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
      gps.time_us = t;
      gps.position = Vec3(in.gps_ned[0], in.gps_ned[1], in.gps_ned[2]);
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
  heliest::Estimator<float> estimator_;
};

using Backend = EstimatorBackend;

// Static storage, constructed in heliest_fw_init (no static constructors to run at start-up).
alignas(Backend) unsigned char storage[sizeof(Backend)];
Backend* backend = nullptr;

}  // namespace

extern "C" std::uint8_t heliest_fw_init(const float quaternion[4], const float position[3]) {
  backend = new (storage) Backend();
  return backend->init(Quat(quaternion[0], quaternion[1], quaternion[2], quaternion[3]),
                       Vec3(position[0], position[1], position[2]));
}

extern "C" void heliest_fw_step(const heliest_fw_input* in, heliest_fw_output* out) {
  if (backend == nullptr || in == nullptr || out == nullptr) {
    if (out != nullptr) out->status = code(heliest::Status::not_initialised);
    return;
  }
  backend->step(*in, *out);
}

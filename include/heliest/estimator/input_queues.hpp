#pragma once
// The Estimator's inputs: one single-producer/single-consumer ring per sensor (spsc_ring.hpp) and
// their accounting (received: push() calls, dropped: refused by a full ring), and the order in which
// the loop takes the queued aiding samples (the earliest due first).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "heliest/common/time.hpp"
#include "heliest/estimator/samples.hpp"
#include "heliest/estimator/spsc_ring.hpp"

namespace heliest {

/// The Estimator's inputs, in the order of Estimate's SensorStatus fields.
enum class Sensor : std::uint8_t { imu = 0, inclinometer, compass, gps, none };
inline constexpr std::size_t sensor_count = 4;
constexpr std::size_t index(Sensor s) { return static_cast<std::size_t>(s); }

template <typename Scalar, std::size_t ImuCapacity, std::size_t AidingCapacity>
class InputQueues {
 public:
  // ---- producer side (one producer per sensor, any thread) --------------------------------
  bool push(const ImuSample<Scalar>& s) { return push_to(imu_, s, Sensor::imu); }
  bool push(const InclinometerSample<Scalar>& s) { return push_to(inclinometer_, s, Sensor::inclinometer); }
  bool push(const CompassSample<Scalar>& s) { return push_to(compass_, s, Sensor::compass); }
  bool push(const GpsSample<Scalar>& s) { return push_to(gps_, s, Sensor::gps); }

  // ---- consumer side (the estimator loop) ----------------------------------------------------
  SpscRing<ImuSample<Scalar>, ImuCapacity>& imu() { return imu_; }
  SpscRing<InclinometerSample<Scalar>, AidingCapacity>& inclinometer() { return inclinometer_; }
  SpscRing<CompassSample<Scalar>, AidingCapacity>& compass() { return compass_; }
  SpscRing<GpsSample<Scalar>, AidingCapacity>& gps() { return gps_; }

  /// The aiding sensor whose queued front sample is the earliest among those due (time tag at or
  /// before `reached`, or any when `all`); ties go inclinometer, compass, GPS. Sensor::none if none.
  Sensor next_due(TimeUs reached, bool all) const {
    Sensor which = Sensor::none;
    TimeUs best = 0;
    const auto consider = [&](const auto* p, Sensor s) {
      if (p && (all || p->time_us <= reached) && (which == Sensor::none || p->time_us < best))
        best = p->time_us, which = s;
    };
    consider(inclinometer_.front(), Sensor::inclinometer);
    consider(compass_.front(), Sensor::compass);
    consider(gps_.front(), Sensor::gps);
    return which;
  }

  std::uint32_t received(Sensor s) const { return received_[index(s)].load(std::memory_order_relaxed); }
  std::uint32_t dropped(Sensor s) const { return dropped_[index(s)].load(std::memory_order_relaxed); }

 private:
  template <typename Ring, typename Sample>
  bool push_to(Ring& ring, const Sample& s, Sensor which) {
    received_[index(which)].fetch_add(1, std::memory_order_relaxed);
    if (ring.push(s)) return true;
    dropped_[index(which)].fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  SpscRing<ImuSample<Scalar>, ImuCapacity> imu_;
  SpscRing<InclinometerSample<Scalar>, AidingCapacity> inclinometer_;
  SpscRing<CompassSample<Scalar>, AidingCapacity> compass_;
  SpscRing<GpsSample<Scalar>, AidingCapacity> gps_;
  std::array<std::atomic<std::uint32_t>, sensor_count> received_{};
  std::array<std::atomic<std::uint32_t>, sensor_count> dropped_{};
};

}  // namespace heliest

#pragma once
// The Estimator's inputs: one single-producer/single-consumer ring per sensor (spsc_ring.hpp) and
// their accounting (received: push() calls, dropped: refused by a full ring), and the order in which
// the loop takes the queued aiding samples (the earliest due first).
//
// The raw vector sensors count on the slot of the angle sensor whose place they take: accelerometer
// samples on the inclinometers' (the tilt sensor), magnetometer samples on the compass's (the heading
// sensor). Their rings hold ImuCapacity samples: they come at IMU-like rates.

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

/// The aiding queues, as next_due() names them.
enum class Queue : std::uint8_t { inclinometer, compass, gps, accelerometer, magnetometer, none };

template <typename Scalar, std::size_t ImuCapacity, std::size_t AidingCapacity>
class InputQueues {
 public:
  // ---- producer side (one producer per sensor, any thread) --------------------------------
  bool push(const ImuSample<Scalar>& s) { return push_to(imu_, s, Sensor::imu); }
  bool push(const InclinometerSample<Scalar>& s) { return push_to(inclinometer_, s, Sensor::inclinometer); }
  bool push(const CompassSample<Scalar>& s) { return push_to(compass_, s, Sensor::compass); }
  bool push(const GpsSample<Scalar>& s) { return push_to(gps_, s, Sensor::gps); }
  bool push(const AccelerometerSample<Scalar>& s) { return push_to(accelerometer_, s, Sensor::inclinometer); }
  bool push(const MagnetometerSample<Scalar>& s) { return push_to(magnetometer_, s, Sensor::compass); }

  // ---- consumer side (the estimator loop) ----------------------------------------------------
  SpscRing<ImuSample<Scalar>, ImuCapacity>& imu() { return imu_; }
  SpscRing<InclinometerSample<Scalar>, AidingCapacity>& inclinometer() { return inclinometer_; }
  SpscRing<CompassSample<Scalar>, AidingCapacity>& compass() { return compass_; }
  SpscRing<GpsSample<Scalar>, AidingCapacity>& gps() { return gps_; }
  SpscRing<AccelerometerSample<Scalar>, ImuCapacity>& accelerometer() { return accelerometer_; }
  SpscRing<MagnetometerSample<Scalar>, ImuCapacity>& magnetometer() { return magnetometer_; }

  /// A sample the loop derived itself (the tilt of tilt_from_imu): counted as received on its slot,
  /// so that every sample still ends in exactly one bucket. Consumer side only.
  void note_derived(Sensor which) { received_[index(which)].fetch_add(1, std::memory_order_relaxed); }

  /// The aiding sensor whose queued front sample is the earliest among those due (time tag at or
  /// before `reached`, or any when `all`); ties go inclinometer, compass, GPS, accelerometer,
  /// magnetometer. Queue::none if none.
  Queue next_due(TimeUs reached, bool all) const {
    Queue which = Queue::none;
    TimeUs best = 0;
    const auto consider = [&](const auto* p, Queue s) {
      if (p && (all || p->time_us <= reached) && (which == Queue::none || p->time_us < best))
        best = p->time_us, which = s;
    };
    consider(inclinometer_.front(), Queue::inclinometer);
    consider(compass_.front(), Queue::compass);
    consider(gps_.front(), Queue::gps);
    consider(accelerometer_.front(), Queue::accelerometer);
    consider(magnetometer_.front(), Queue::magnetometer);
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
  SpscRing<AccelerometerSample<Scalar>, ImuCapacity> accelerometer_;
  SpscRing<MagnetometerSample<Scalar>, ImuCapacity> magnetometer_;
  std::array<std::atomic<std::uint32_t>, sensor_count> received_{};
  std::array<std::atomic<std::uint32_t>, sensor_count> dropped_{};
};

}  // namespace heliest

// 100 000 Estimator steps with every kind of sample and the heap watched: the counting operator new
// and the counting C allocator, which Eigen's allocator calls (support/alloc_counter.hpp; in every
// build type).

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "heliest/estimator/estimator.hpp"
#include "sensor_feed.hpp"
#include "support/alloc_counter.hpp"

namespace heliest::test {
namespace {

/// raw: the accelerometer and magnetometer vectors (averaged, converted) in place of the angle
/// sensors, and GPS fixes with velocity (the 6-row update).
template <typename S, bool raw = false>
void run() {
  SensorFeed feed(9, Eigen::Vector3d::Zero());
  EstimatorConfig<S> cfg;
  static Estimator<S> storage(cfg);  // static: built before the counted loop
  auto* est = &storage;
  est->initialise(feed.tr.attitude(0).cast<S>(), feed.tr.position(0).cast<S>(), feed.tr.velocity(0).cast<S>());
  // Samples made beforehand: the feed's own arithmetic is not under test.
  std::vector<ImuSample<S>> imu;
  imu.reserve(1000);
  for (int k = 1; k <= 1000; ++k) imu.push_back(feed.imu<S>(k));
  const AllocationCount count;
  {
    const AllocationWindow no_heap;
    TimeUs offset = 0;
    for (int step = 0; step < 100000; ++step) {
      const int k = step % 1000;
      if (k == 0 && step) offset += 10000000;
      auto s = imu[std::size_t(k)];
      s.time_us += offset;
      est->push(s);
      if (raw) {
        est->push(AccelerometerSample<S>{s.time_us, Vector3<S>(S(0), S(-1.9), S(-9.6))});
        if (k % 5 == 0) est->push(MagnetometerSample<S>{s.time_us, Vector3<S>(S(0.2), S(-0.06), S(0.45))});
        if (k % 100 == 0) {
          GpsSample<S> g{s.time_us - 2000, Vector3<S>::Zero(), S(2), S(3)};
          g.velocity_sigma = S(0.2);
          est->push(g);
        }
      } else {
        if (k % 10 == 0) {
          est->push(InclinometerSample<S>{s.time_us, S(0.2), S(0)});
          est->push(CompassSample<S>{s.time_us, S(0.3)});
        }
        if (k % 100 == 0) est->push(GpsSample<S>{s.time_us - 2000, Vector3<S>::Zero(), S(0)});
      }
      const auto& e = est->step(s.time_us);
      if (e.steps == 0) std::abort();
    }
  }
  const auto r = count.result();
  EXPECT_EQ(r.news, 0) << "operator new called";
  EXPECT_EQ(r.heap, 0) << "heap request (malloc: Eigen's allocator)";
  EXPECT_EQ(est->estimate().imu.received, 100000u);
  if (raw) {
    EXPECT_GT(est->estimate().inclinometer.fused + est->estimate().compass.fused, 0u);
  }
}

TEST(EstimatorNoAllocation, HundredThousandStepsDouble) { run<double>(); }
TEST(EstimatorNoAllocation, HundredThousandStepsFloat) { run<float>(); }
TEST(EstimatorNoAllocation, RawVectorsAndGpsVelocityDouble) { run<double, true>(); }
TEST(EstimatorNoAllocation, RawVectorsAndGpsVelocityFloat) { run<float, true>(); }

}  // namespace
}  // namespace heliest::test

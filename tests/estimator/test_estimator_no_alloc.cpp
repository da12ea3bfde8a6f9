// 100 000 Estimator steps with every kind of sample, heap allocation made an error (Eigen's runtime
// check) and counted (global operator new).

#include <gtest/gtest.h>

#include "heliest/estimator/estimator.hpp"
#include "sensor_feed.hpp"
#include "alloc_counter.hpp"

namespace {

using heliest::test::allocations;

template <typename S>
void run() {
  heliest::test::SensorFeed feed(9, Eigen::Vector3d::Zero());
  heliest::EstimatorConfig<S> cfg;
  static heliest::Estimator<S> storage(cfg);  // static: built before the counted loop
  auto* est = &storage;
  est->initialise(feed.tr.attitude(0).cast<S>(), feed.tr.position(0).cast<S>(), feed.tr.velocity(0).cast<S>());
  // Samples made beforehand: the feed's own arithmetic is not under test.
  std::vector<heliest::ImuSample<S>> imu;
  imu.reserve(1000);
  for (int k = 1; k <= 1000; ++k) imu.push_back(feed.imu<S>(k));
  const long before = allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  heliest::TimeUs offset = 0;
  for (int step = 0; step < 100000; ++step) {
    const int k = step % 1000;
    if (k == 0 && step) offset += 10000000;
    auto s = imu[std::size_t(k)];
    s.time_us += offset;
    est->push(s);
    if (k % 10 == 0) {
      est->push(heliest::InclinometerSample<S>{s.time_us, S(0.2), S(0)});
      est->push(heliest::CompassSample<S>{s.time_us, S(0.3)});
    }
    if (k % 100 == 0) est->push(heliest::GpsSample<S>{s.time_us - 2000, heliest::Vector3<S>::Zero(), S(0)});
    const auto& e = est->step(s.time_us);
    if (e.steps == 0) std::abort();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_EQ(est->estimate().imu.received, 100000u);
}

TEST(EstimatorNoAllocation, HundredThousandStepsDouble) { run<double>(); }
TEST(EstimatorNoAllocation, HundredThousandStepsFloat) { run<float>(); }

}  // namespace

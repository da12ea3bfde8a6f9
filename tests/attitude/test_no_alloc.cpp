// Propagation and every update with the heap watched: the counting operator new and the counting C
// allocator, which Eigen's allocator calls (support/alloc_counter.hpp; in every build type).

#include <gtest/gtest.h>

#include "heliest/attitude/attitude_filter.hpp"
#include "support/alloc_counter.hpp"

namespace heliest::test {
namespace {

template <typename S>
AllocationCount::Result allocations_in_filter_loop() {
  AttitudeFilter<S> f;
  f.initialise(Quaternion<S>());
  const AllocationCount count;
  {
    const AllocationWindow no_heap;
    for (int i = 0; i < 10000; ++i) {
      f.propagate(Vector3<S>(S(0.1), S(-0.2), S(0.3)), S(0.01));
      f.propagate_increment(Vector3<S>(S(0.001), S(-0.002), S(0.003)), S(0.01));
      if (i % 10 == 0) {
        f.update_inclinometers(S(0.01), S(-0.01));
        f.update_compass(S(0.02));
        f.update_attitude(Quaternion<S>());
        // The vector updates (issue 13), their models and the generic update they call.
        f.update_gravity_at(f.quaternion(), Vector3<S>(S(0.1), S(-0.2), S(-9.8)), Vector3<S>::Zero());
        f.update_field_at(f.quaternion(), Vector3<S>(S(0.2), S(0.01), S(0.45)), Vector3<S>(S(0.2), S(0), S(0.45)));
        f.update_field_heading_at(f.quaternion(), Vector3<S>(S(0.2), S(0.01), S(0.45)), Vector3<S>(S(0.2), S(0), S(0.45)));
        f.update_zero_rate(Vector3<S>(S(0.001), S(0), S(0)));
      }
    }
  }
  return count.result();
}

TEST(NoAllocation, AttitudeFilterDouble) {
  const auto r = allocations_in_filter_loop<double>();
  EXPECT_EQ(r.news, 0);
  EXPECT_EQ(r.heap, 0);
}
TEST(NoAllocation, AttitudeFilterFloat) {
  const auto r = allocations_in_filter_loop<float>();
  EXPECT_EQ(r.news, 0);
  EXPECT_EQ(r.heap, 0);
}

// The oracle's own sanity, in this build type: a new and an Eigen dynamic matrix are both seen.
TEST(NoAllocation, TheCountersWork) {
  const AllocationCount count;
  int* volatile p = new int(3);  // volatile: the allocation may not be elided
  delete p;
  {
    const AllocationWindow no_heap;
    Eigen::MatrixXd m(8, 8);
    m.setZero();
    EXPECT_EQ(m.sum(), 0.0);
  }
  const auto r = count.result();
  EXPECT_EQ(r.news, 1);
  EXPECT_GE(r.heap, 1);
}

}  // namespace
}  // namespace heliest::test

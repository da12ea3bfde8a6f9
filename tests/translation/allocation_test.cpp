// No heap: propagate and update many times, in both modes and both scalars, with every global
// operator new and every C-allocator request (Eigen's allocator calls malloc, not new) counted
// (support/alloc_counter.hpp; in every build type).

#include <gtest/gtest.h>

#include "heliest/translation/translation_filter.hpp"
#include "support/alloc_counter.hpp"
#include "support/scalars.hpp"
#include "support/trajectory.hpp"

namespace heliest::test {
namespace {

template <typename Scalar>
class Allocation : public ::testing::Test {};
TYPED_TEST_SUITE(Allocation, Scalars);

TYPED_TEST(Allocation, NoneOverManyPropagationsAndUpdates) {
  using S = TypeParam;
  using V3 = heliest::Vector3<S>;
  const CoordinatedTurn traj;
  const V3 f_b = cast3<S>(traj.specific_force(3.0));
  const auto C = cast33<S>(traj.attitude(3.0));
  for (const bool fixed_gain : {false, true}) {
    heliest::TranslationFilterConfig<S> cfg;  // the config computes the chi-square gate: outside
    cfg.fixed_gain = fixed_gain;
    heliest::TranslationFilter<S> f(cfg);
    ASSERT_EQ(f.initialise(V3::Zero()), Status::ok);
    const AllocationCount count;
    int accepted = 0;
    {
      const AllocationWindow no_heap;
      // 100 000 IMU steps at 100 Hz and a fix every second, both propagation forms.
      for (int k = 1; k <= 100000; ++k) {
        const Status s =
            (k & 1) ? f.propagate(f_b, C, S(0.01)) : f.propagate_increment(V3(f_b * S(0.01)), C, S(0.01));
        if (s != Status::ok) break;
        if (k % 100 == 0) accepted += f.update_gps(f.position()).accepted();
      }
    }
    const auto r = count.result();
    EXPECT_EQ(r.news, 0) << "operator new called";
    EXPECT_EQ(r.heap, 0) << "heap request (malloc: Eigen's allocator)";
    EXPECT_EQ(f.counters().propagations, 100000u);
    EXPECT_EQ(accepted, 1000);
  }
}

TEST(AllocationCheck, TheCountersWork) {
  // The oracle's own sanity, in this build type: an Eigen dynamic matrix and a new are both seen.
  const AllocationCount count;
  {
    const AllocationWindow no_heap;
    Eigen::MatrixXd m(8, 8);
    m.setZero();
    EXPECT_EQ(m.sum(), 0.0);
  }
  int* volatile p = new int(3);  // volatile: the allocation may not be elided
  delete p;
  const auto r = count.result();
  EXPECT_GE(r.heap, 1);
  EXPECT_EQ(r.news, 1);
}

}  // namespace
}  // namespace heliest::test

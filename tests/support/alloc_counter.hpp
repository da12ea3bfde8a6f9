#pragma once
// The no-allocation check: counts every heap allocation a piece of code makes, in every build type.
//
// Two ways onto the heap are watched:
//  - the global operator new and new[] (replaced, counting, in alloc_counter.cpp);
//  - Eigen's own allocator (aligned_malloc and friends call malloc, not new). Eigen reports those
//    through eigen_assert when EIGEN_RUNTIME_NO_MALLOC is defined and malloc is disallowed, but
//    NDEBUG (every Release build) compiles eigen_assert out. eigen_malloc_check.hpp, force-included
//    first in every source of a no-allocation executable (heliest_no_alloc_test() in
//    tests/support/CMakeLists.txt), defines EIGEN_RUNTIME_NO_MALLOC and an eigen_assert whose heap
//    check counts.
//
// Usage: `const AllocationCount count; { const AllocationWindow no_heap; ...code... }` then
// `EXPECT_EQ(count.result().total(), 0)`: the window makes Eigen's allocator count as well.

#include "support/eigen_malloc_check.hpp"

namespace heliest::test {

/// Calls of the global operator new / new[] since the program started.
long operator_new_calls() noexcept;
/// Eigen heap requests made while malloc was disallowed (an AllocationWindow), since the start.
long eigen_assert_failures() noexcept;

/// Forbids Eigen's allocator while alive (its requests then count as eigen_assert failures).
class AllocationWindow {
 public:
  AllocationWindow() { Eigen::internal::set_is_malloc_allowed(false); }
  ~AllocationWindow() { Eigen::internal::set_is_malloc_allowed(true); }
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;
};

/// A snapshot of both counters; result() counts the allocations made after it.
class AllocationCount {
 public:
  struct Result {
    long news;   ///< operator new / new[] calls
    long eigen;  ///< Eigen heap requests made inside an AllocationWindow
    long total() const { return news + eigen; }
  };
  AllocationCount() : news_(operator_new_calls()), eigen_(eigen_assert_failures()) {}
  Result result() const { return {operator_new_calls() - news_, eigen_assert_failures() - eigen_}; }

 private:
  long news_, eigen_;
};

}  // namespace heliest::test

#pragma once
// The no-allocation check: counts every heap allocation a piece of code makes, in every build type.
//
// Two counts (alloc_counter.cpp, linked by heliest_no_alloc_test() in tests/support/CMakeLists.txt):
//  - calls of the global operator new and new[] (replaced, counting), anywhere;
//  - heap requests of the C allocator (malloc, calloc, realloc and the aligned ones, replaced,
//    counting, forwarding to glibc's) made on this thread while an AllocationWindow is open. Eigen's
//    allocator and operator new both end there; nothing in the code under test is compiled
//    differently for the check.
//
// Usage: `const AllocationCount count; { const AllocationWindow no_heap; ...code... }` then
// `EXPECT_EQ(count.result().total(), 0)`.

namespace heliest::test {

/// Calls of the global operator new / new[] since the program started.
long operator_new_calls() noexcept;
/// C-allocator requests made inside AllocationWindows, since the start.
long heap_requests_in_windows() noexcept;
void open_allocation_window(bool open) noexcept;

/// While alive, this thread's heap requests count.
class AllocationWindow {
 public:
  AllocationWindow() { open_allocation_window(true); }
  ~AllocationWindow() { open_allocation_window(false); }
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;
};

/// A snapshot of both counters; result() counts the allocations made after it.
class AllocationCount {
 public:
  struct Result {
    long news;  ///< operator new / new[] calls
    long heap;  ///< heap requests made inside an AllocationWindow (Eigen's among them)
    long total() const { return news + heap; }
  };
  AllocationCount() : news_(operator_new_calls()), heap_(heap_requests_in_windows()) {}
  Result result() const { return {operator_new_calls() - news_, heap_requests_in_windows() - heap_}; }

 private:
  long news_, heap_;
};

}  // namespace heliest::test

// The counters behind alloc_counter.hpp: a replacing, counting global operator new and new[], and the
// sink of the counting eigen_assert. Linked into no-allocation executables only (they replace the
// program's operator new).

#include "support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_news{0};
std::atomic<long> g_eigen{0};
}  // namespace

namespace heliest::test {
long operator_new_calls() noexcept { return g_news.load(); }
long eigen_assert_failures() noexcept { return g_eigen.load(); }
void count_eigen_assert_failure() noexcept { ++g_eigen; }
}  // namespace heliest::test

// Not inlined: at -O1 (the sanitizer build) GCC otherwise sees new's malloc meet free() at the call
// site and warns of a mismatch (-Wmismatched-new-delete) that replacing both sides makes correct.
[[gnu::noinline]] void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

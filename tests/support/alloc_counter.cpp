// The counters behind alloc_counter.hpp: a replacing, counting global operator new and new[], and
// the C allocator replaced by one that counts the requests made inside an AllocationWindow and
// hands every request to glibc's own (__libc_malloc and friends, which glibc exports for this). A
// program may replace malloc (the GNU C Library manual, "Replacing malloc": malloc, free, calloc
// and realloc, and the aligned ones so that none bypasses the count); the functions not replaced
// (valloc, pvalloc) still take the same heap. Linked into no-allocation executables only. Eigen's
// allocator (aligned_malloc, handmade_aligned_malloc) ends in malloc in every build type, so the
// count needs nothing of Eigen's EIGEN_RUNTIME_NO_MALLOC, which NDEBUG compiles out.

#include "support/alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_news{0};
std::atomic<long> g_heap{0};
thread_local bool t_window = false;  // an AllocationWindow is open on this thread
void note() noexcept {
  if (t_window) g_heap.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace heliest::test {
long operator_new_calls() noexcept { return g_news.load(); }
long heap_requests_in_windows() noexcept { return g_heap.load(); }
void open_allocation_window(bool open) noexcept { t_window = open; }
}  // namespace heliest::test

extern "C" {
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  note();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

// Not inlined: at -O1 GCC otherwise sees new's malloc meet free() at the call site and warns of a
// mismatch (-Wmismatched-new-delete) that replacing both sides makes correct.
[[gnu::noinline]] void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) {
  ++g_news;
  if (void* p = malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { free(p); }

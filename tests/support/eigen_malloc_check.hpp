#pragma once
// Force-included (-include) before anything else in the sources of a no-allocation executable: turns
// on Eigen's runtime heap check and makes it count instead of vanishing under NDEBUG. It must
// precede every Eigen header, which is why it is not left to include order.
//
// Only the heap check is changed: Eigen's one assertion that begins "is_malloc_allowed()" (in
// check_that_malloc_is_allowed(), Eigen/src/Core/util/Memory.h) counts. Every other eigen_assert is
// Eigen's own (eigen_plain_assert: compiled out under NDEBUG, live in the sanitizer build), chosen
// at compile time from the stringised condition, so the code under test is the build's own code.

#ifdef EIGEN_CORE_H
#error "eigen_malloc_check.hpp must come before any Eigen header (force-include it)"
#endif

namespace heliest::test {
void count_eigen_assert_failure() noexcept;

/// Whether a stringised eigen_assert condition is Eigen's heap check.
constexpr bool is_eigen_malloc_check(const char* condition) {
  const char* prefix = "is_malloc_allowed()";
  for (; *prefix; ++prefix, ++condition)
    if (*condition != *prefix) return false;
  return true;
}
}  // namespace heliest::test

#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#define eigen_assert(x)                                                                \
  do {                                                                                 \
    if constexpr (::heliest::test::is_eigen_malloc_check(#x)) {                        \
      if (!static_cast<bool>(x)) ::heliest::test::count_eigen_assert_failure();        \
    } else {                                                                           \
      eigen_plain_assert(x);                                                           \
    }                                                                                  \
  } while (false)

#include <Eigen/Core>

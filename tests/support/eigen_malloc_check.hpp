#pragma once
// Force-included (-include) before anything else in the sources of a no-allocation executable: turns
// on Eigen's runtime heap check and makes its assertion count instead of vanishing under NDEBUG. It
// must precede every Eigen header, which is why it is not left to include order.

#ifdef EIGEN_CORE_H
#error "eigen_malloc_check.hpp must come before any Eigen header (force-include it)"
#endif

namespace heliest::test {
void count_eigen_assert_failure() noexcept;
}

#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#define eigen_assert(x)                                               \
  do {                                                                \
    if (!static_cast<bool>(x)) ::heliest::test::count_eigen_assert_failure(); \
  } while (false)

#include <Eigen/Core>

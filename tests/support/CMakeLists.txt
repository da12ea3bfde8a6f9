# The test support library (namespace heliest::test): one RNG (the simulator's xoshiro256**, header
# only, so nothing of the simulator is linked), one scalar list, the flight truths, the allocation
# counter. Every test executable made by heliest_add_test links heliest_test_support.
add_library(heliest_test_support INTERFACE)
target_include_directories(heliest_test_support INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(heliest_test_support INTERFACE heliest::heliest GTest::gtest)

# The no-allocation check (alloc_counter.hpp): the counting operator new and the counting C
# allocator (malloc and friends, forwarding to glibc's; Eigen's allocator ends there), linked as
# objects into the executable so that they replace the library's for the whole program. Nothing of
# the code under test is compiled differently: the test links the same heliest_instances as the
# deployed programs and uses the precompiled header like every other test.
add_library(heliest_test_alloc_counter OBJECT alloc_counter.cpp)
target_link_libraries(heliest_test_alloc_counter PRIVATE heliest_test_support heliest_warnings)
# -fno-builtin: these functions are the allocator, not calls of it, and GCC may not reason about
# malloc, calloc and free as its builtins inside their own definitions (it folds a malloc and a
# memset into a calloc, for one).
target_compile_options(heliest_test_alloc_counter PRIVATE -fno-builtin)

# heliest_no_alloc_test(TARGET): makes a heliest_add_test executable a no-allocation one (the
# counters linked). Not in the sanitizer build, whose allocator is the sanitizer's (the tests are
# RELEASE_ONLY and TARGET does not exist there).
function(heliest_no_alloc_test target)
  if(NOT TARGET ${target})
    return()
  endif()
  target_link_libraries(${target} PRIVATE heliest_test_alloc_counter)
endfunction()

# The test support library (namespace heliest::test): one RNG (the simulator's xoshiro256**, header
# only, so nothing of the simulator is linked), one scalar list, the flight truths, the allocation
# counter. Every test executable made by heliest_add_test links heliest_test_support.
add_library(heliest_test_support INTERFACE)
target_include_directories(heliest_test_support INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(heliest_test_support INTERFACE heliest::heliest GTest::gtest)

# The no-allocation check (alloc_counter.hpp): the counting operator new and the counting
# eigen_assert, force-included first in every source of the executable so that Eigen's own heap
# requests are seen in Release builds too (NDEBUG removes Eigen's assertion otherwise).
set(HELIEST_EIGEN_MALLOC_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/eigen_malloc_check.hpp CACHE INTERNAL "")
add_library(heliest_test_alloc_counter OBJECT alloc_counter.cpp)
target_link_libraries(heliest_test_alloc_counter PRIVATE heliest_test_support heliest_project_flags)
target_compile_options(heliest_test_alloc_counter PRIVATE "SHELL:-include ${HELIEST_EIGEN_MALLOC_CHECK}")

# heliest_no_alloc_test(TARGET): makes a heliest_add_test executable a no-allocation one.
function(heliest_no_alloc_test target)
  target_compile_options(${target} PRIVATE "SHELL:-include ${HELIEST_EIGEN_MALLOC_CHECK}")
  # The filters and the Estimator instantiated here, under the check, not taken from
  # heliest_instances (compiled without it): every source of the target undefines the switch, so
  # none refers to the library's instantiations and the linker takes none of them.
  target_compile_options(${target} PRIVATE -UHELIEST_EXTERN_TEMPLATES)
  target_link_libraries(${target} PRIVATE heliest_test_alloc_counter)
endfunction()

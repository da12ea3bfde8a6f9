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
target_link_libraries(heliest_test_alloc_counter PRIVATE heliest_test_support heliest_warnings)
target_compile_options(heliest_test_alloc_counter PRIVATE "SHELL:-include ${HELIEST_EIGEN_MALLOC_CHECK}")

# The filters and the Estimator instantiated under the check: heliest_instances' sources compiled
# a second time with the counting eigen_assert force-included, so that a heap request anywhere in
# the code under test is counted. The no-allocation executables link this copy instead of
# heliest_instances (which the deployed programs link, and which knows nothing of the counter); it
# saves each of them instantiating every filter itself (20-60 CPU-seconds a test under GCC 12).
# Not in the sanitizer build, where the no-allocation tests are not built (RELEASE_ONLY).
if(NOT HELIEST_SANITIZE)
  add_library(heliest_instances_checked STATIC ${HELIEST_INSTANCE_SOURCES})
  target_link_libraries(heliest_instances_checked PUBLIC heliest PRIVATE heliest_warnings)
  target_compile_definitions(heliest_instances_checked PUBLIC HELIEST_EXTERN_TEMPLATES)
  target_compile_options(heliest_instances_checked PUBLIC "SHELL:-include ${HELIEST_EIGEN_MALLOC_CHECK}")
endif()

# heliest_no_alloc_test(TARGET): makes a heliest_add_test executable a no-allocation one: every
# source of TARGET and the filter instantiations it calls compiled under the check, the counting
# operator new linked. heliest_project_flags (warnings and heliest_instances) is swapped for
# heliest_warnings and heliest_instances_checked, so no unchecked instantiation is in the program.
# (The check's force-include reaches TARGET's sources as a usage requirement of the checked copy.)
# TARGET's other libraries must not bring heliest_instances (through heliest_project_flags): both
# copies define the same symbols, and the linker would take either without a word.
function(heliest_no_alloc_test target)
  if(NOT TARGET ${target})  # RELEASE_ONLY, in the sanitizer build
    return()
  endif()
  get_target_property(libs ${target} LINK_LIBRARIES)
  foreach(lib IN LISTS libs)
    if(TARGET ${lib} AND NOT lib STREQUAL "heliest_project_flags")
      get_target_property(theirs ${lib} INTERFACE_LINK_LIBRARIES)
      if(theirs MATCHES "heliest_project_flags|heliest_instances")
        message(FATAL_ERROR "heliest_no_alloc_test(${target}): ${lib} links heliest_instances, "
                            "whose filters are not compiled under the allocation check")
      endif()
    endif()
  endforeach()
  list(TRANSFORM libs REPLACE "^heliest_project_flags$" "heliest_warnings;heliest_instances_checked")
  set_property(TARGET ${target} PROPERTY LINK_LIBRARIES ${libs})
  target_link_libraries(${target} PRIVATE heliest_test_alloc_counter)
  # No precompiled Eigen (HELIEST_TEST_PCH): the check must come before Eigen's headers.
  set_property(TARGET ${target} PROPERTY HELIEST_NO_ALLOC ON)
endfunction()

find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(WARNING "heliest: GoogleTest not found, tests not built (tools/setup test installs it)")
  return()
endif()
include(GoogleTest)

# GoogleTest's and Eigen's headers precompiled once for every test executable (GCC: parsing them
# is a second or more of each test file's compile). Off in the sanitizer build (clang), so that
# there every test file is compiled from its own includes alone and a missing one is found.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT HELIEST_SANITIZE)
  set(pch_default ON)
else()
  set(pch_default OFF)
endif()
option(HELIEST_TEST_PCH "Precompile GoogleTest and Eigen headers for the test executables" ${pch_default})
# The test files' own code at the project's optimisation level (-O2 in tools/setup's Release;
# test_properties_attitude.cpp avoids the one construct GCC 12 then reports falsely, -Warray-bounds).
set(HELIEST_TEST_OPT "")
# (-O0 for the test files in the sanitizer build was tried: clang compiles one in half the time,
# 61 against 129 CPU-s, but the flight truths and simulations the tests integrate are their own
# code, and the fault-injection tests ran ten times slower, 4.7 -> 44 s: the pass took longer.)

if(HELIEST_TEST_PCH)
  # The header is compiled with this target's flags; every heliest_add_test target has the same
  # ones (GCC refuses a header compiled otherwise: -Winvalid-pch, an error under -Werror).
  add_library(heliest_test_pch OBJECT support/pch.cpp)
  target_link_libraries(heliest_test_pch PRIVATE heliest::heliest heliest_project_flags heliest_test_support)
  target_compile_options(heliest_test_pch PRIVATE ${HELIEST_TEST_OPT})
  target_precompile_headers(heliest_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                            <Eigen/Cholesky> <Eigen/LU>)
endif()

# The few long tests carry a COST (seconds, roughly, on 2 cores): ctest -j starts tests in
# decreasing cost, and on a fresh build it has no timings of its own, so without one a long test
# may start last and run alone at the end (docs/testing.md, "CI time").

# heliest_add_test(NAME SOURCES a.cpp ... [LIBS ...] [LABELS ...] [RELEASE_ONLY])
# One gtest executable, its tests discovered into ctest.
# RELEASE_ONLY: not built in the sanitizer build (HELIEST_SANITIZE). For the suites of closed-form
# fixed-size math (kernels, quaternions, the filters' equations, their typed property and Monte
# Carlo suites) and the no-allocation checks: they handle no buffers, indices, input or time, and
# the code they test runs under the sanitizers anyway, inside the Estimator, the I/O and the fuzz
# targets. They are two fifths of the sanitizer build's compile time (docs/testing.md).
function(heliest_add_test name)
  cmake_parse_arguments(T "RELEASE_ONLY" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(T_RELEASE_ONLY AND HELIEST_SANITIZE)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE heliest::heliest heliest_project_flags heliest_test_support GTest::gtest_main
                        ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${HELIEST_TEST_OPT})
  if(HELIEST_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM heliest_test_pch)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

# The test support library (tests/support/: heliest_test_support, heliest_no_alloc_test()).
add_subdirectory(support)

# Each area keeps its own tests; an area appears here once it exists.
foreach(area math attitude translation ins estimator embedded sim results can tools package fuzz hostile settings realdata)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

if(HELIEST_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

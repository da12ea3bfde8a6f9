cmake_minimum_required(VERSION 3.25)
project(heliest
  VERSION 0.1.0
  DESCRIPTION "Kalman-filter state estimation for small autonomous helicopters (Jun, Roumeliotis, Sukhatme 1999)"
  LANGUAGES CXX)

# Are we the top-level project, or pulled in with add_subdirectory()?
set(HELIEST_IS_TOP ${PROJECT_IS_TOP_LEVEL})

option(HELIEST_BUILD_TESTS "Build the test suite" ${HELIEST_IS_TOP})
option(HELIEST_BUILD_SIM "Build the helicopter simulator (sim/)" ${HELIEST_IS_TOP})
option(HELIEST_BUILD_TOOLS "Build the CAN reader and the command-line tools (src/, tools/)" ${HELIEST_IS_TOP})
option(HELIEST_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${HELIEST_IS_TOP})
option(HELIEST_SANITIZE "Build the project's own targets with ASan and UBSan" OFF)
option(HELIEST_FUZZ "Also build the libFuzzer targets (clang; the sanitizer build)" OFF)
if(HELIEST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HELIEST_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (tools/run-tests --sanitize does)")
  endif()
  # The sanitizers on every translation unit; libFuzzer's coverage instrumentation only on the code
  # the fuzz targets run (their inputs, the CAN library, the filter and Estimator instantiations:
  # HELIEST_FUZZ_COVERAGE), so that the rest of the suite does not run instrumented. The fuzz
  # targets add -fsanitize=fuzzer for libFuzzer's main().
  # Debug information as line tables only: the reports keep their files, lines and inlined frames,
  # and the instrumented build compiles about a quarter faster than with -g (docs/testing.md).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
  set(HELIEST_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

# --- the library: header-only, needs only Eigen -------------------------------------------
add_library(heliest INTERFACE)
add_library(heliest::heliest ALIAS heliest)
target_include_directories(heliest INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(heliest INTERFACE Eigen3::Eigen)
target_compile_features(heliest INTERFACE cxx_std_17)

# --- flags for the project's own targets only (consumers get none of these) ---------------
# heliest_warnings: warnings and sanitizers; heliest_project_flags adds heliest_instances (below).
add_library(heliest_warnings INTERFACE)
target_compile_options(heliest_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  # clang's -Wpedantic: GoogleTest's TYPED_TEST_SUITE(Name, Types) leaves its variadic part empty.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-gnu-zero-variadic-macro-arguments>)
if(HELIEST_SANITIZE)
  # GCC 12 with the sanitizers' instrumentation reports maybe-uninitialized inside the standard
  # library (std::function in <regex>) where nothing is: kept as a warning, not an error, there
  # (clang, which tools/run-tests --sanitize uses, has no such warning).
  target_compile_options(heliest_warnings INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
    $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized>)
  target_link_options(heliest_warnings INTERFACE -fsanitize=address,undefined)
endif()
target_compile_features(heliest_warnings INTERFACE cxx_std_17)

# The filters and the Estimator for float and double, instantiated once. GCC spends most of a test
# file's compile time instantiating them (overload resolution in Eigen's expression templates,
# about 10-20 s per class and scalar); with HELIEST_EXTERN_TEMPLATES their headers declare these
# instantiations extern, so the project's other translation units only call them. Consumers of the
# header-only library see none of this, and it is built only for the project's own targets that
# link it (EXCLUDE_FROM_ALL: a build of the library alone, as a package or a subdirectory, compiles
# nothing).
# (tests/support/ builds a second copy from the same sources for the no-allocation tests.)
set(HELIEST_INSTANCE_SOURCES
  src/instances/attitude_filter_float.cpp src/instances/attitude_filter_double.cpp
  src/instances/translation_filter_float.cpp src/instances/translation_filter_double.cpp
  src/instances/estimator_float.cpp src/instances/estimator_double.cpp
  src/instances/ins_filter_float.cpp src/instances/ins_filter_double.cpp)
list(TRANSFORM HELIEST_INSTANCE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(heliest_instances STATIC EXCLUDE_FROM_ALL ${HELIEST_INSTANCE_SOURCES})
target_link_libraries(heliest_instances PUBLIC heliest PRIVATE heliest_warnings)
target_compile_definitions(heliest_instances PUBLIC HELIEST_EXTERN_TEMPLATES)
target_compile_options(heliest_instances PRIVATE ${HELIEST_FUZZ_COVERAGE})

add_library(heliest_project_flags INTERFACE)
target_link_libraries(heliest_project_flags INTERFACE heliest_warnings heliest_instances)

if(HELIEST_IS_TOP AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(HELIEST_BUILD_TOOLS)
  add_subdirectory(src)
  add_subdirectory(tools)
endif()
if(HELIEST_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(HELIEST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- install and package export ---------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/heliest DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS heliest EXPORT heliestTargets)
install(EXPORT heliestTargets
  NAMESPACE heliest::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heliest)
configure_package_config_file(cmake/heliestConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/heliestConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heliest)
# Header-only: the package is architecture independent.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/heliestConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/heliestConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/heliestConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heliest)

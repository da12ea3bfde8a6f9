find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(WARNING "heliest: GoogleTest not found, tests not built (tools/setup test installs it)")
  return()
endif()
include(GoogleTest)

# heliest_add_test(NAME SOURCES a.cpp ... [LIBS ...] [LABELS ...])
# One gtest executable, its tests discovered into ctest.
function(heliest_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE heliest::heliest heliest_project_flags heliest_test_support GTest::gtest_main
                        ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

# The test support library (tests/support/: heliest_test_support, heliest_no_alloc_test()).
add_subdirectory(support)

# Each area keeps its own tests; an area appears here once it exists.
foreach(area math attitude translation estimator embedded sim results can tools package fuzz hostile settings realdata)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

if(HELIEST_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

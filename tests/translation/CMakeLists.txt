# Translational error-state filter (paper section 4, eqs. 1-7).
heliest_add_test(translation_tests
  SOURCES steady_state_test.cpp propagation_test.cpp nees_test.cpp gate_and_input_test.cpp
    test_properties_translation.cpp
  LABELS translation RELEASE_ONLY)

# GPS fixes with their own accuracy and velocity (Monte Carlo NEES): a small unit of its own.
heliest_add_test(translation_gps_accuracy_tests
  SOURCES gps_accuracy_test.cpp
  LABELS translation RELEASE_ONLY)

# Its own executable: it replaces the global operator new and counts Eigen's heap requests.
heliest_add_test(translation_allocation_tests
  SOURCES allocation_test.cpp
  LABELS translation RELEASE_ONLY)
heliest_no_alloc_test(translation_allocation_tests)

if(HELIEST_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(translation_bench ${PROJECT_SOURCE_DIR}/tests/bench/translation_bench.cpp)
    target_link_libraries(translation_bench PRIVATE heliest::heliest heliest_project_flags benchmark::benchmark)
  endif()
endif()

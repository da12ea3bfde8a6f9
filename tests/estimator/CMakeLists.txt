heliest_add_test(test_estimator SOURCES test_dead_reckoning.cpp test_estimator.cpp test_estimator_nees.cpp)
heliest_add_test(test_estimator_no_alloc SOURCES test_estimator_no_alloc.cpp RELEASE_ONLY)
heliest_no_alloc_test(test_estimator_no_alloc)
heliest_add_test(test_estimator_faults SOURCES test_estimator_faults.cpp test_integrity.cpp)
# The Estimator's parts, each on its own (one small translation unit each).
heliest_add_test(test_estimator_parts SOURCES test_estimator_parts.cpp test_divergence_monitor.cpp
                 test_estimator_clock.cpp test_realignment.cpp)
# The clock test reads the 3500 the I/O boundary builds (src/io/system_status.hpp, header-only).
target_include_directories(test_estimator_parts PRIVATE ${PROJECT_SOURCE_DIR}/src)
# A real IMU's inputs: accelerometer and magnetometer vectors, IMU intervals from the time tags, GPS
# accuracy and velocity (issue 12).
heliest_add_test(test_estimator_raw SOURCES test_raw_inputs.cpp)
# Tilt without a heading source, a late heading, recovery from large errors (issue 13).
heliest_add_test(test_estimator_recovery SOURCES test_estimator_recovery.cpp test_tilt_lowpass.cpp)
# The coupled mode (issue 14): the loop around the 15-state filter.
heliest_add_test(test_estimator_coupled SOURCES test_estimator_coupled.cpp)

# The real-data tools (tools/heliest_tools: the importers, heliest-allan, heliest-magcal), tested
# in Python with unittest from the build's virtual environment (tools/setup test makes it and sets
# HELIEST_PYTHON). Tests on the public PX4 logs read them from HELIEST_REALDATA or
# ../shared/realdata beside the source tree, and skip (exit 77) when neither exists.
set(HELIEST_PYTHON "" CACHE FILEPATH "Python with the packages of tools/deps/python.txt (tools/setup test sets it)")
if(NOT HELIEST_PYTHON)
  message(WARNING "heliest: HELIEST_PYTHON not set, the real-data tools' tests are not registered "
                  "(tools/setup test makes BUILD/venv and sets it)")
  return()
endif()

# The static IMU record of the Allan test: the simulator's own sensor model (sim/).
if(TARGET heliest::sim)
  add_executable(heliest_sim_static_imu sim_static_imu.cpp)
  target_link_libraries(heliest_sim_static_imu PRIVATE heliest::sim heliest_project_flags)
endif()

# heliest_add_python_test(NAME SCRIPT [ARGS...]): one unittest script, run from the source tree's
# tests/realdata with the tools' package on the path; exit 77 is a skip.
function(heliest_add_python_test name script)
  add_test(NAME ${name} COMMAND ${HELIEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS realdata TIMEOUT 120 SKIP_RETURN_CODE 77
    ENVIRONMENT "HELIEST_SOURCE_DIR=${PROJECT_SOURCE_DIR};HELIEST_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}")
endfunction()

heliest_add_python_test(realdata_formats test_formats.py)
heliest_add_python_test(realdata_magcal test_magcal.py)
heliest_add_python_test(realdata_ros2_import test_ros2_import.py)
if(TARGET heliest_sim_static_imu)
  heliest_add_python_test(realdata_allan test_allan.py $<TARGET_FILE:heliest_sim_static_imu>)
  set_tests_properties(realdata_allan PROPERTIES COST 7)
endif()
heliest_add_python_test(realdata_ulog_import test_ulog_import.py)
heliest_add_python_test(realdata_real_logs test_real_logs.py)
heliest_add_python_test(realdata_compare test_compare.py)
# heliest itself on the two shortest logs, against bounds from the physics (test_agreement.py).
if(TARGET heliest-run)
  heliest_add_python_test(realdata_agreement test_agreement.py)
  set_tests_properties(realdata_agreement PROPERTIES ENVIRONMENT
    "HELIEST_SOURCE_DIR=${PROJECT_SOURCE_DIR};HELIEST_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR};HELIEST_RUN=$<TARGET_FILE:heliest-run>")
  # heliest-run's magnetic_model against pygeomag on a grid, the shipped files against their .COF.
  heliest_add_python_test(realdata_magnetic_model test_magnetic_model.py)
  set_tests_properties(realdata_magnetic_model PROPERTIES ENVIRONMENT
    "HELIEST_SOURCE_DIR=${PROJECT_SOURCE_DIR};HELIEST_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR};HELIEST_RUN=$<TARGET_FILE:heliest-run>")
endif()
# The test bed (issue 13): its metrics on hand-made errors; end to end with the peers (skips without them).
heliest_add_python_test(testbed_metrics test_testbed_metrics.py)
set_tests_properties(testbed_metrics PROPERTIES LABELS "realdata;testbed")
# The peers' timing script of tools/make-performance on a short hover (skips without the peers).
heliest_add_python_test(peer_timing test_peer_timing.py)
set_tests_properties(peer_timing PROPERTIES LABELS "realdata;testbed")
if(TARGET heliest-run AND TARGET heliest-testbed)
  heliest_add_python_test(testbed_peers test_testbed_peers.py $<TARGET_FILE:heliest-testbed> $<TARGET_FILE:heliest-run>)
  set_tests_properties(testbed_peers PROPERTIES LABELS "realdata;testbed" TIMEOUT 300 COST 9)
endif()

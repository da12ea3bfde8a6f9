# Simulator tests: each checks the model against an independent oracle (analytic solutions, the
# report's trim table, quadrature, statistical bounds).
# The support shared with the library, tools and tests: wrap_pi, the one RNG and the one number
# parser. Linked without the simulator, as tests, tools and fuzzers use them.
heliest_add_test(sim_support_test
  SOURCES test_support_lib.cpp
  LABELS sim)
heliest_add_test(sim_model_test
  SOURCES test_rigid_body.cpp test_trim.cpp
  LIBS heliest::sim
  LABELS sim)
target_compile_definitions(sim_model_test PRIVATE HELIEST_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The small helicopter (the X-Cell 60 of Gavrilets, Mettler and Feron) against its publication.
heliest_add_test(sim_xcell60_test
  SOURCES test_xcell60.cpp
  LIBS heliest::sim
  LABELS sim)
heliest_add_test(sim_sensor_test
  SOURCES test_sensors.cpp
  LIBS heliest::sim
  LABELS sim)
heliest_add_test(sim_closed_loop_test
  SOURCES test_closed_loop.cpp
  LIBS heliest::sim
  LABELS sim)
heliest_add_test(sim_estimator_loop_test
  SOURCES test_estimator_loop.cpp
  LIBS heliest::sim
  LABELS sim)
heliest_add_test(sim_step_test
  SOURCES test_step_convergence.cpp
  LIBS heliest::sim
  LABELS sim)
# The Monte Carlo runner (heliest-results): deterministic for any thread count, summaries from the
# runs; the guidance outer loop of the long runs.
heliest_add_test(sim_monte_carlo_test
  SOURCES test_monte_carlo.cpp test_guidance.cpp
  LIBS heliest::sim
  LABELS sim)
# The paper's verification (heliest-results --combinations, issue 16 part 5): every helicopter,
# controller and feedback source, its goals; short scenarios, about a second.
heliest_add_test(sim_combinations_test
  SOURCES test_combinations.cpp
  LIBS heliest::sim
  LABELS sim)
heliest_add_test(sim_faults_test
  SOURCES test_faults.cpp
  LIBS heliest::sim
  LABELS sim)
# The --capture path's frame faults, end to end (needs the CAN tools' candump reader).
if(TARGET heliest_sim_capture)
  heliest_add_test(sim_capture_faults_test
    SOURCES test_capture_faults.cpp
    LIBS heliest_sim_capture
    LABELS sim)
endif()
# heliest-sim's output files: written whole or not at all, and a FIFO or device stays what it was.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND AND TARGET heliest-sim)
  add_test(NAME sim_outputs
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_outputs.py $<TARGET_FILE:heliest-sim>)
  set_tests_properties(sim_outputs PROPERTIES LABELS sim TIMEOUT 120)
endif()
# The test bed's generator (heliest-testbed): kinematics, sensors and the dipole against oracles.
heliest_add_test(sim_testbed_test
  SOURCES test_testbed.cpp
  LIBS heliest::sim
  LABELS testbed)
# The linear controller (LQR from the hover linearisation, issue 16 part 3): its Riccati solution,
# margins and the nonlinear step responses of both helicopters.
heliest_add_test(sim_lqr_test
  SOURCES test_lqr.cpp
  LIBS heliest::sim
  LABELS sim)
# Rotor-harmonic vibration on the IMU (issue 16 part 4): its exact increment, its aliasing, the
# estimator with and without it.
heliest_add_test(sim_vibration_test
  SOURCES test_vibration.cpp
  LIBS heliest::sim
  LABELS sim)

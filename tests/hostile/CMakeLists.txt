# Hostile conditions beyond the unit tests (issue 7): heliest-run under valgrind memcheck on a
# simulated capture, and a shortened soak (tools/soak) through capture, decoding and estimation.
if(NOT TARGET heliest-run OR NOT TARGET heliest-sim OR NOT TARGET heliest_sim_capture)
  return()
endif()

set(capture ${CMAKE_CURRENT_BINARY_DIR}/memcheck-capture.log)
add_test(NAME hostile_memcheck_capture
  COMMAND heliest-sim --duration 5 --seed 3 --feedback estimator --out ${CMAKE_CURRENT_BINARY_DIR}/memcheck-run.csv
          --capture ${capture})
set_tests_properties(hostile_memcheck_capture PROPERTIES LABELS valgrind FIXTURES_SETUP memcheck_capture)

find_program(VALGRIND valgrind)
if(VALGRIND AND NOT HELIEST_SANITIZE)
  # Any invalid access, use of uninitialised memory or leak fails the test (--error-exitcode).
  add_test(NAME hostile_heliest_run_memcheck
    COMMAND ${VALGRIND} --tool=memcheck --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect
            --track-origins=yes $<TARGET_FILE:heliest-run> --log ${capture} --out ${CMAKE_CURRENT_BINARY_DIR}/memcheck-estimate.csv)
  set_tests_properties(hostile_heliest_run_memcheck PROPERTIES LABELS valgrind FIXTURES_REQUIRED memcheck_capture TIMEOUT 600)
elseif(NOT HELIEST_SANITIZE)
  message(WARNING "heliest: valgrind not found, the memcheck test is not run (tools/setup test installs it)")
endif()

if(TARGET heliest-soak)
  # Half an hour in 10-minute windows, with a lossy bus: counters consistent, errors bounded,
  # memory flat (the 24-hour run: tools/soak/README.md). Under the sanitizers, where the simulated
  # flight runs some twenty times slower, twelve minutes in 4-minute windows: the same checks over
  # as many windows.
  if(HELIEST_SANITIZE)
    set(_soak_span --hours 0.2 --window 240)
  else()
    set(_soak_span --hours 0.5 --window 600)
  endif()
  add_test(NAME hostile_soak_short
    COMMAND heliest-soak ${_soak_span} --seed 5 --drop-rate 0.001 --corrupt-rate 0.001
            --json ${CMAKE_CURRENT_BINARY_DIR}/soak-short.json)
  set_tests_properties(hostile_soak_short PROPERTIES LABELS soak TIMEOUT 600 COST 40)
endif()

# Fuzz targets (issue 7): the frame decoder, the candump reader, the sensor CSV reader and the
# Estimator. ctest replays the committed corpus (corpus/<target>/: hand-made hostile inputs and every
# input a fuzzing run once failed on) and seeds made from a simulated capture through each target's
# replay binary; with HELIEST_FUZZ=ON (clang: the sanitizer build, tools/run-tests --sanitize) each
# is also a libFuzzer binary for tools/run-fuzz.
set(fuzz_targets frame_decoder estimator)
if(TARGET heliest_can_io)
  list(APPEND fuzz_targets candump sensor_csv)
endif()

# Each target's LLVMFuzzerTestOneInput is compiled once (an object library) and linked twice: with
# replay_main.cpp as heliest_fuzz_<t>_replay (what ctest runs, in every build) and, in a HELIEST_FUZZ
# build, with libFuzzer's main() as heliest_fuzz_<t> (what tools/run-fuzz runs).
foreach(t IN LISTS fuzz_targets)
  add_library(heliest_fuzz_${t}_input OBJECT fuzz_${t}.cpp)
  target_link_libraries(heliest_fuzz_${t}_input PUBLIC heliest::heliest heliest_project_flags)
  target_compile_options(heliest_fuzz_${t}_input PRIVATE ${HELIEST_FUZZ_COVERAGE})
  if(t STREQUAL "candump" OR t STREQUAL "sensor_csv")
    target_link_libraries(heliest_fuzz_${t}_input PUBLIC heliest::can_io)
  endif()
  add_executable(heliest_fuzz_${t}_replay replay_main.cpp)
  target_link_libraries(heliest_fuzz_${t}_replay PRIVATE heliest_fuzz_${t}_input)
  if(HELIEST_FUZZ)
    add_executable(heliest_fuzz_${t} $<TARGET_OBJECTS:heliest_fuzz_${t}_input>)
    target_link_libraries(heliest_fuzz_${t} PRIVATE heliest::heliest heliest_project_flags
                          $<$<OR:$<STREQUAL:${t},candump>,$<STREQUAL:${t},sensor_csv>>:heliest::can_io>)
    target_link_options(heliest_fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

if(NOT TARGET heliest_can_io)
  return()
endif()
add_executable(heliest_fuzz_seeds make_seeds.cpp)
target_link_libraries(heliest_fuzz_seeds PRIVATE heliest::heliest heliest::can_io heliest_project_flags)

if(NOT TARGET heliest-sim)
  return()
endif()
# The replay under ctest: seeds from a 3 s simulated capture, plus the committed corpus.
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_test(NAME fuzz_seeds_capture
  COMMAND heliest-sim --duration 3 --seed 7 --out ${CMAKE_CURRENT_BINARY_DIR}/seed-run.csv
          --capture ${CMAKE_CURRENT_BINARY_DIR}/seed-capture.log)
add_test(NAME fuzz_seeds_make COMMAND heliest_fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/seed-capture.log ${seeds})
set_tests_properties(fuzz_seeds_capture PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_capture)
set_tests_properties(fuzz_seeds_make PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_capture FIXTURES_SETUP fuzz_seeds)
foreach(t IN LISTS fuzz_targets)
  add_test(NAME fuzz_replay_${t} COMMAND heliest_fuzz_${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${seeds}/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds)
endforeach()

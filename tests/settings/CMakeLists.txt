# Settings files (src/settings/): round trips, every key to its member, presets, the doc, one test
# per kind of error, and the programs' --config / --print-config.
if(NOT TARGET heliest::settings)
  return()
endif()
heliest_add_test(settings_test
  SOURCES fields.cpp test_roundtrip.cpp test_errors.cpp test_hostile.cpp
  LIBS heliest::settings
  LABELS settings)
target_compile_definitions(settings_test PRIVATE HELIEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The simulator's estimator takes the loaded settings (ScenarioConfig::estimator).
if(TARGET heliest::sim)
  heliest_add_test(settings_sim_test
    SOURCES test_sim_config.cpp
    LIBS heliest::settings heliest::sim
    LABELS settings sim)
endif()
# The programs' --config and --print-config.
if(TARGET heliest-run AND TARGET heliest-sim)
  add_test(NAME settings_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:heliest-run>
                                     $<TARGET_FILE:heliest-sim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(settings_cli PROPERTIES LABELS settings)
endif()

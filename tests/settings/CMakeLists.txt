# Settings files (src/settings/): round trips, every key to its member, presets, the doc, one test
# per kind of error, and the programs' --config / --print-config.
if(NOT TARGET heliest::settings)
  return()
endif()
heliest_add_test(settings_test
  SOURCES fields.cpp test_roundtrip.cpp test_errors.cpp
  LIBS heliest::settings
  LABELS settings)
target_compile_definitions(settings_test PRIVATE HELIEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# heliest::settings (namespace heliest::settings): the settings-file layer. TOML files <-> the
# library's plain structs (EstimatorConfig and its filters' configs) and io::SensorFrames; errors
# name the file, line and key. Outside the header-only core: the library knows no file format.
#
# toml++ (Debian libtomlplusplus-dev, header-only): a complete TOML 1.0 parser for C++17 that keeps
# the source line and column of every key and value, which the error messages need; no run-time
# dependency. Compiled in one translation unit (read.cpp).
# Debian's package also ships a shared build of it (with exceptions): not used, the header-only
# mode keeps the programs free of a shared library (heliest-run runs in the vcan test guest).
find_path(TOMLPLUSPLUS_INCLUDE_DIR toml++/toml.h)
if(NOT TOMLPLUSPLUS_INCLUDE_DIR)
  message(FATAL_ERROR "heliest: toml++ not found (Debian: libtomlplusplus-dev; tools/setup installs it)")
endif()

add_library(heliest_settings STATIC keys.cpp format.cpp read.cpp check.cpp write.cpp)
add_library(heliest::settings ALIAS heliest_settings)
target_include_directories(heliest_settings PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(heliest_settings SYSTEM PRIVATE ${TOMLPLUSPLUS_INCLUDE_DIR})
target_link_libraries(heliest_settings PUBLIC heliest::heliest PRIVATE heliest_project_flags)

add_executable(heliest-settings-doc doc_main.cpp)
target_link_libraries(heliest-settings-doc PRIVATE heliest_settings heliest_project_flags)

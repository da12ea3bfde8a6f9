find_package(CLI11 CONFIG REQUIRED)
add_executable(heliest-attitude-demo main.cpp)
target_link_libraries(heliest-attitude-demo PRIVATE heliest::heliest CLI11::CLI11 heliest_project_flags)
target_include_directories(heliest-attitude-demo PRIVATE ${PROJECT_SOURCE_DIR}/src)  # io/cli.hpp, header-only
install(TARGETS heliest-attitude-demo)
# No test runs the demo: the sanitizer build (which builds for its tests) leaves it out.
if(HELIEST_SANITIZE)
  set_target_properties(heliest-attitude-demo PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()

# Builds heliest's install tree in a scratch prefix and a tiny consumer project against it through
# find_package(heliest), then another that pulls heliest in with add_subdirectory(), and runs both.
add_test(NAME package_consumers
  COMMAND ${CMAKE_COMMAND}
    -DHELIEST_SOURCE=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumers.cmake)
set_tests_properties(package_consumers PROPERTIES LABELS package TIMEOUT 600 COST 20)

# heliest::can_io, namespace heliest::io: the Linux side of CAN (SocketCAN reader and sender, candump
# log files, message sources), the WGS-84 <-> local NED conversion of GPS fixes, and (header-only,
# src/io/) the boundary between messages and the Estimator: message -> sample, Estimate -> 3500,
# 3501 and CSV, and the loop heliest-run and heliest-soak share.
#
# GeographicLib (Debian's libgeographiclib-dev) does the geodesy: a well-kept implementation of the
# exact ellipsoidal transforms, better than writing them again. Linked statically so that programs
# copied into the vcan test guest need no extra shared library.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp)
find_library(GEOGRAPHICLIB_LIBRARY NAMES libGeographicLib.a GeographicLib)
if(NOT GEOGRAPHICLIB_INCLUDE_DIR OR NOT GEOGRAPHICLIB_LIBRARY)
  message(FATAL_ERROR "heliest: GeographicLib not found (Debian: libgeographiclib-dev; tools/setup installs it)")
endif()

add_library(heliest_can_io STATIC candump_log.cpp local_frame.cpp message_source.cpp sensor_csv.cpp sensor_csv_stream.cpp sensor_csv_v2.cpp socketcan.cpp)
add_library(heliest::can_io ALIAS heliest_can_io)
target_include_directories(heliest_can_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(heliest_can_io SYSTEM PUBLIC ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(heliest_can_io PUBLIC heliest::heliest ${GEOGRAPHICLIB_LIBRARY} PRIVATE heliest_project_flags)
target_compile_options(heliest_can_io PRIVATE ${HELIEST_FUZZ_COVERAGE})  # CMakeLists.txt, HELIEST_FUZZ

# Linux-side code (SocketCAN reader and sender, candump logs). Each part adds itself here.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/can/CMakeLists.txt)
  add_subdirectory(can)
endif()
# The settings-file layer (TOML <-> the Estimator's settings structs).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/settings/CMakeLists.txt)
  add_subdirectory(settings)
endif()

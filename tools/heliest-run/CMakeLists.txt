# heliest-run: the Estimator as a program (live CAN, candump capture or sensor CSV in; CSV and 3501 out).
add_executable(heliest-run main.cpp)
target_link_libraries(heliest-run PRIVATE heliest::can_io heliest::settings heliest_project_flags)
install(TARGETS heliest-run)

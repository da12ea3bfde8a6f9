# The coupled inertial filter (issue 14, docs/ins.md).
# Its measurement models' Jacobians against differences, the strapdown step against a quadrature,
# alignment, and bad input: built and run under the sanitizers too.
heliest_add_test(test_ins SOURCES test_ins_filter.cpp test_ins_alignment.cpp test_ins_flight_alignment.cpp test_ins_late.cpp LABELS ins)
# Closed-form math against matrix exponentials and GeographicLib, and the Monte Carlo NEES: like the
# other filters' math suites, Release only (tests/CMakeLists.txt, RELEASE_ONLY).
heliest_add_test(test_ins_math SOURCES test_ins_transition.cpp test_normal_gravity.cpp test_ins_nees.cpp
  LIBS heliest::can_io LABELS ins RELEASE_ONLY)

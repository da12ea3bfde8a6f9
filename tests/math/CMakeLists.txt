heliest_add_test(test_math SOURCES test_kernels.cpp test_quaternion.cpp test_chi_square.cpp
  # The typed property suite (support/edge_cases.hpp), one TU per object.
  test_properties_kernels.cpp test_properties_quaternion.cpp test_spd_solve.cpp RELEASE_ONLY)

heliest_add_test(test_attitude SOURCES test_transition.cpp test_propagation.cpp test_attitude_filter.cpp
  test_properties_attitude.cpp)
# Allocation is made an error here: a separate executable, so the counting operator new and Eigen's
# counted heap check (heliest_no_alloc_test) cover nothing but the code under test.
heliest_add_test(test_attitude_no_alloc SOURCES test_no_alloc.cpp)
heliest_no_alloc_test(test_attitude_no_alloc)
# The accelerometer / magnetometer conversion (vector_sensors.hpp), pure functions: its own small unit.
heliest_add_test(test_vector_sensors SOURCES test_vector_sensors.cpp)

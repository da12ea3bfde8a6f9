// The explicit instantiation of AttitudeFilter<float>: compiled once here instead of in every
// translation unit of the project that uses it (HELIEST_EXTERN_TEMPLATES, CMakeLists.txt).
#include "heliest/attitude/attitude_filter.hpp"

template class heliest::AttitudeFilter<float>;

// The explicit instantiation of Estimator<float> with its default capacities (see
// attitude_filter_float.cpp).
#include "heliest/estimator/estimator.hpp"

template class heliest::Estimator<float>;

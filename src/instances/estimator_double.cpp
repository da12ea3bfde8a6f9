// The explicit instantiation of Estimator<double> with its default capacities (see
// attitude_filter_double.cpp).
#include "heliest/estimator/estimator.hpp"

template class heliest::Estimator<double>;

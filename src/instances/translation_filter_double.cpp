// The explicit instantiation of TranslationFilter<double> (see attitude_filter_double.cpp).
#include "heliest/translation/translation_filter.hpp"

template class heliest::TranslationFilter<double>;

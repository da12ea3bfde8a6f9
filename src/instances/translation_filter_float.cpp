// The explicit instantiation of TranslationFilter<float> (see attitude_filter_float.cpp).
#include "heliest/translation/translation_filter.hpp"

template class heliest::TranslationFilter<float>;

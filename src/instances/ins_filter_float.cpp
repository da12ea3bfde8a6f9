// The explicit instantiation of InsFilter<float>: compiled once here instead of in every translation
// unit of the project that uses it (HELIEST_EXTERN_TEMPLATES, CMakeLists.txt).
#include "heliest/ins/ins_filter.hpp"

template class heliest::InsFilter<float>;

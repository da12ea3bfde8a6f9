#pragma once
// Values as TOML text: numbers that read back to the same double (shortest round-trip form), and
// each kind of key's value (the writer and the generated doc share these).

#include <string>

#include "settings/keys.hpp"

namespace heliest::settings {

/// The shortest decimal that reads back to x exactly, always a TOML float ("1.0", "1e-06", "nan").
std::string format_real(double x);
/// A key's value in s as a TOML value.
std::string format_value(const Key& k, const Settings& s);
/// The value in the key's display unit for a comment ("0.009 deg/s/sqrt(Hz)"), empty when none.
std::string format_display(const Key& k, const Settings& s);

}  // namespace heliest::settings

#pragma once
// Number checks for the programs' CLI11 options (heliest-run, heliest-can, heliest-soak): the one
// number parser (heliest_sim/parse.hpp, as heliest-sim's options use) and messages that say what is wrong ("'fast' is
// not a number", "must be > 0") instead of CLI11's numeric-range text.
#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

#include "heliest_sim/parse.hpp"

namespace heliest::io {

// Accepts a finite number x with lo <= x <= hi (open at a bound where strict is set).
inline CLI::Validator number_in(double lo, double hi, bool strict_lo = false, const std::string& what = "") {
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        double x = 0;
        if (!heliest_sim::parse_finite(s, x)) return "'" + s + "' is not a number";
        if (strict_lo ? !(x > lo) : !(x >= lo)) return what.empty() ? "'" + s + "' is too small" : what;
        if (!(x <= hi)) return what.empty() ? "'" + s + "' is too large" : what;
        return std::string();
      },
      "NUMBER");
}
inline CLI::Validator positive() { return number_in(0, HUGE_VAL, true, "must be > 0"); }
inline CLI::Validator non_negative() { return number_in(0, HUGE_VAL, false, "must be >= 0"); }

}  // namespace heliest::io

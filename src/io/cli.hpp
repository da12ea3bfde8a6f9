#pragma once
// Number checks for the programs' CLI11 options (heliest-run, heliest-can, heliest-soak): the one
// number parser (heliest_support/parse.hpp, as heliest-sim's options use) and messages that say what is wrong ("'fast' is
// not a number", "must be > 0") instead of CLI11's numeric-range text.
#include <CLI/CLI.hpp>

#include <cmath>
#include <optional>
#include <string>

#include "heliest_support/parse.hpp"

namespace heliest::io {

// Accepts a finite number x with lo <= x <= hi (open at a bound where strict is set).
inline CLI::Validator number_in(double lo, double hi, bool strict_lo = false, const std::string& what = "") {
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        double x = 0;
        if (!heliest_support::parse_finite(s, x)) return "'" + s + "' is not a number";
        if (strict_lo ? !(x > lo) : !(x >= lo)) return what.empty() ? "'" + s + "' is too small" : what;
        if (!(x <= hi)) return what.empty() ? "'" + s + "' is too large" : what;
        return std::string();
      },
      "NUMBER");
}
inline CLI::Validator positive() { return number_in(0, HUGE_VAL, true, "must be > 0"); }
inline CLI::Validator non_negative() { return number_in(0, HUGE_VAL, false, "must be >= 0"); }

// Parses the command line into app's options. Nothing when the program is to go on; otherwise the
// exit status to return at once: 0 after --help (printed), 2 after a usage error (printed with
// CLI11's message naming the option).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return std::nullopt;
}

}  // namespace heliest::io

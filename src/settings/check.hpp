#pragma once
// The checks on values read from a settings file: the library's own validate() / config_status()
// of each struct (so that a range lives in one place), attributed to the keys that break them, and
// the cross checks the library does not make (consistent periods and limits, valid rotations).

#include <cstdint>
#include <string>
#include <vector>

#include "settings/keys.hpp"

namespace heliest::settings {

/// A key the file set, and where.
struct Assigned {
  const Key* key;
  std::int64_t line, column;
};

/// Appends an Error for every check merged fails. base: the values of the keys the file left out.
void check(const Settings& merged, const Settings& base, const std::vector<Assigned>& set, const std::string& source,
           std::vector<Error>& errors);

}  // namespace heliest::settings

#pragma once
// Reading back what the programs print: lines of a text and the comma-separated fields of a line.

#include <sstream>
#include <string>
#include <vector>

namespace heliest::test {

/// The comma-separated fields of one line; a trailing comma ends with an empty field.
inline std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> v;
  std::string c;
  std::istringstream in(line);
  while (std::getline(in, c, ',')) v.push_back(c);
  if (!line.empty() && line.back() == ',') v.push_back("");
  return v;
}

}  // namespace heliest::test

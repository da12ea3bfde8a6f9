#pragma once
// Reading back what the programs print: the comma-separated fields of a line, and a CSV file's
// header and numeric rows.

#include <cstddef>
#include <cstdlib>
#include <fstream>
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

/// A CSV a program wrote: its header's names and its rows as numbers (an empty or non-numeric field
/// reads 0, as atof has it).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// The index of the column called name, or header.size() when there is none.
  std::size_t column(const std::string& name) const {
    std::size_t i = 0;
    while (i < header.size() && header[i] != name) ++i;
    return i;
  }
};

inline CsvTable read_csv_table(const std::string& path) {
  CsvTable t;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) t.header = split_fields(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const auto& f : split_fields(line)) row.push_back(std::atof(f.c_str()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace heliest::test

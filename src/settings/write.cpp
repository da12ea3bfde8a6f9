// Settings -> TOML text (--print-config) and the key reference of docs/settings.md, both from the
// key table.
#include <cstring>
#include <sstream>

#include "settings/format.hpp"
#include "settings/keys.hpp"

namespace heliest::settings {
namespace {

std::string unit_text(const Key& k) {
  if (!k.unit[0]) return std::string();
  if (std::strcmp(k.unit, "1") == 0) return "dimensionless";
  if (std::strcmp(k.unit, "us") == 0) return "microseconds (integer)";
  return k.unit;
}

// A markdown table cell: '|' escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string write_toml(const Settings& s, const std::string& header) {
  std::ostringstream out;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << (line.empty() ? "#" : "# " + line) << "\n";
  out << "# heliest settings file (TOML). Units: SI (rad, rad/s, s, m, m/s, m/s^2, gauss); the times\n"
         "# are integer microseconds, in the keys ending in _us. Each key: meaning; unit; accepted values.\n";
  for (const char* table : tables()) {
    out << "\n[" << table << "]\n";
    for (const Key& k : keys()) {
      if (std::strcmp(k.table, table) != 0) continue;
      std::string unit = unit_text(k);
      const std::string shown = format_display(k, s);
      if (!shown.empty()) unit += " (" + shown + ")";
      out << "# " << k.meaning << ";" << (unit.empty() ? "" : " " + unit + ";") << " " << k.range << "\n";
      out << k.name << " = " << format_value(k, s) << "\n";
    }
  }
  return out.str();
}

std::string reference_markdown() {
  const Settings defaults;
  std::ostringstream out;
  for (const char* table : tables()) {
    out << "\n### [" << table << "]\n\n";
    out << "| key | unit | default | accepted values | meaning |\n|---|---|---|---|---|\n";
    for (const Key& k : keys()) {
      if (std::strcmp(k.table, table) != 0) continue;
      std::string def = "`" + format_value(k, defaults) + "`";
      const std::string shown = format_display(k, defaults);
      if (!shown.empty()) def += " (" + shown + ")";
      out << "| `" << k.name << "` | " << (k.unit[0] ? k.unit : "-") << " | " << cell(def) << " | " << cell(k.range)
          << " | " << cell(k.meaning) << " |\n";
    }
  }
  return out.str();
}

}  // namespace heliest::settings

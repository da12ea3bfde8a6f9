// TOML text -> Settings: parse (toml++), walk the tables, type-check and assign every known key,
// report unknown ones (with the nearest known key), then the value checks (check.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#define TOML_HEADER_ONLY 1  // the implementation compiled here (CMakeLists.txt)
#define TOML_EXCEPTIONS 0
// toml++ 3.3 states preconditions of its parser as TOML_ASSERT_ASSUME: an assert with asserts on
// (the sanitizer build), an optimiser assumption without (clang's __builtin_assume). Malformed
// text reaches some of them (found by tests/settings' mutated files: parse_key on "[[[1]]]",
// parse_value; fixed upstream after 3.3, marzer/tomlplusplus PR 301), and a false assumption is
// undefined behaviour: both are turned off here, so that toml++ goes on to its own parse error
// ("expected bare key starting character ...": tests/settings/test_errors.cpp; the sanitizer build
// checks that it gets there without a memory error).
#include <toml++/impl/preprocessor.h>
#undef TOML_ASSERT_ASSUME
#define TOML_ASSERT_ASSUME(expr) static_cast<void>(0)
#include <toml++/toml.h>

#include "settings/check.hpp"
#include "settings/format.hpp"
#include "settings/keys.hpp"

namespace heliest::settings {

std::string to_string(const Error& e) {
  std::string s = e.source;
  if (e.line > 0) s += ":" + std::to_string(e.line);
  if (e.line > 0 && e.column > 0) s += ":" + std::to_string(e.column);
  s += ": ";
  if (!e.key.empty()) s += e.key + ": ";
  return s + e.message;
}

namespace {

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

bool is_table(const std::string& path) {
  for (const char* t : tables())
    if (path == t) return true;
  return false;
}

bool is_table_prefix(const std::string& path) {
  for (const char* t : tables())
    if (std::strncmp(t, path.c_str(), path.size()) == 0 && t[path.size()] == '.') return true;
  return false;
}

const Key* find_key(const std::string& table, const std::string& name) {
  for (const Key& k : keys())
    if (table == k.table && name == k.name) return &k;
  return nullptr;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean ...?)" for a name not in table: the nearest key of the same table within a
// third of the name's length, or the same name in another table.
std::string suggestion(const std::string& table, const std::string& name) {
  for (const Key& k : keys())
    if (name == k.name && table != k.table) return std::string(" (did you mean [") + k.table + "] " + k.name + "?)";
  const Key* best = nullptr;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const Key& k : keys()) {
    if (table != k.table) continue;
    const std::size_t d = edit_distance(name, k.name);
    if (d < best_d) best = &k, best_d = d;
  }
  if (best) return std::string(" (did you mean '") + best->name + "'?)";
  return std::string();
}

std::string table_suggestion(const std::string& path) {
  std::vector<std::string> candidates;
  for (const char* t : tables()) {
    const std::string table(t);
    candidates.push_back(table);
    if (const auto dot = table.find('.'); dot != std::string::npos) candidates.push_back(table.substr(0, dot));
  }
  std::string best;
  std::size_t best_d = 3;
  for (const std::string& t : candidates) {
    const std::size_t d = edit_distance(path, t);
    if (d < best_d) best = t, best_d = d;
  }
  return best.empty() ? std::string() : " (did you mean [" + best + "]?)";
}

std::string table_list() {
  std::string s;
  for (const char* t : tables()) s += std::string(s.empty() ? "" : ", ") + "[" + t + "]";
  return s;
}

// A number: a float, or an integer that a double holds exactly.
bool get_number(const toml::node& n, double& out, std::string& why) {
  if (const auto* f = n.as_floating_point()) return out = f->get(), true;
  if (const auto* i = n.as_integer()) {
    const std::int64_t v = i->get();
    if (std::abs(double(v)) > 9007199254740992.0) return why = "integer too large to convert exactly", false;
    return out = double(v), true;
  }
  why = std::string("expected a number, got ") + type_name(n);
  return false;
}

template <typename T>
bool get_integer(const toml::node& n, T& out, std::int64_t lo, std::int64_t hi, std::string& why) {
  const auto* i = n.as_integer();
  if (!i) {
    why = std::string("expected an integer, got ") + type_name(n);
    if (n.is_floating_point()) why += " (write it without a decimal point or exponent)";
    return false;
  }
  const std::int64_t v = i->get();
  if (v < lo || v > hi) return why = std::to_string(v) + " is out of range (" + std::to_string(lo) + " .. " +
                                     std::to_string(hi) + ")",
                                false;
  out = T(v);
  return true;
}

bool get_vec3(const toml::node& n, Eigen::Vector3d& out, std::string& why, const char* what = "3 numbers") {
  const auto* a = n.as_array();
  if (!a || a->size() != 3) {
    why = std::string("expected an array of ") + what + ", got " +
          (a ? "an array of " + std::to_string(a->size()) : std::string(type_name(n)));
    return false;
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    if (!get_number(*a->get(std::size_t(i)), v(i), why)) return why = "element " + std::to_string(i + 1) + ": " + why, false;
  out = v;
  return true;
}

bool get_mat3(const toml::node& n, Eigen::Matrix3d& out, std::string& why) {
  const auto* a = n.as_array();
  if (!a || a->size() != 3) {
    why = std::string("expected 3 rows of 3 numbers ([[a, b, c], [d, e, f], [g, h, i]]), got ") +
          (a ? "an array of " + std::to_string(a->size()) : std::string(type_name(n)));
    return false;
  }
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d r;
    if (!get_vec3(*a->get(std::size_t(i)), r, why)) return why = "row " + std::to_string(i + 1) + ": " + why, false;
    m.row(i) = r.transpose();
  }
  out = m;
  return true;
}

// Type-checks n against the key's kind and stores it in s; false with why when it does not fit.
bool assign(const Key& k, const toml::node& n, Settings& s, std::string& why) {
  return std::visit(
      [&](auto ref) -> bool {
        auto& v = ref(s);
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return get_number(n, v, why);
        } else if constexpr (std::is_same_v<T, bool>) {
          if (const auto* b = n.as_boolean()) return v = b->get(), true;
          return why = std::string("expected true or false, got ") + type_name(n), false;
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
          return get_vec3(n, v, why);
        } else if constexpr (std::is_same_v<T, Eigen::Matrix3d>) {
          return get_mat3(n, v, why);
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (const auto* str = n.as_string()) return v = str->get(), true;
          return why = std::string("expected a string, got ") + type_name(n), false;
        } else if constexpr (std::is_same_v<T, FilterMode>) {
          const auto* str = n.as_string();
          for (const FilterMode m : {FilterMode::decoupled, FilterMode::coupled})
            if (str && str->get() == to_string(m)) return v = m, true;
          return why = std::string("expected \"decoupled\" or \"coupled\", got ") +
                       (str ? "\"" + str->get() + "\"" : std::string(type_name(n))),
                 false;
        } else if constexpr (std::is_same_v<T, TimeUs>) {
          if (n.is_floating_point())
            return why = "expected an integer number of microseconds, got a float (no decimal point or exponent)",
                   false;
          return get_integer(n, v, std::numeric_limits<TimeUs>::min(), std::numeric_limits<TimeUs>::max(), why);
        } else {
          return get_integer(n, v, std::int64_t(std::numeric_limits<T>::min()),
                             std::int64_t(std::numeric_limits<T>::max()), why);
        }
      },
      k.ref);
}

struct Walker {
  const std::string& source;
  Settings& s;
  std::vector<Assigned>& set;
  std::vector<Error>& errors;

  void error(const toml::source_region& where, const std::string& key, const std::string& message) {
    errors.push_back({source, std::int64_t(where.begin.line), std::int64_t(where.begin.column), key, message});
  }

  void walk(const toml::table& t, const std::string& path) {
    for (auto&& [key, node] : t) {
      const std::string name(key.str());
      const std::string full = path.empty() ? name : path + "." + name;
      if (node.is_table()) {
        if (is_table(full) || is_table_prefix(full)) walk(*node.as_table(), full);
        else if (is_table(path))
          error(key.source(), "[" + path + "] " + name, "unknown key (a table here)" + suggestion(path, name));
        else
          error(key.source(), "[" + full + "]", "unknown table" + table_suggestion(full) + "; the tables are " +
                                                    table_list());
        continue;
      }
      if (is_table(full) || is_table_prefix(full)) {
        error(key.source(), "[" + full + "]", std::string("expected a table, got ") + type_name(node));
        continue;
      }
      const Key* k = is_table(path) ? find_key(path, name) : nullptr;
      if (!k) {
        if (path.empty())
          error(key.source(), name, "key outside any table" + suggestion("", name) + "; the tables are " + table_list());
        else
          error(key.source(), "[" + path + "] " + name, "unknown key" + suggestion(path, name));
        continue;
      }
      std::string why;
      if (!assign(*k, node, s, why)) {
        const bool has_unit = k->unit[0] && std::strcmp(k->unit, "1") != 0 && std::strcmp(k->unit, "us") != 0;
        error(node.source(), key_label(*k), why + (has_unit ? std::string(" (unit: ") + k->unit + ")" : std::string()));
        continue;
      }
      set.push_back({k, std::int64_t(node.source().begin.line), std::int64_t(node.source().begin.column)});
    }
  }
};

}  // namespace

ReadResult read_text(std::string_view text, const std::string& source, const Settings& base) {
  ReadResult r;
  r.settings = base;
  toml::parse_result parsed = toml::parse(text, source);
  if (!parsed) {
    const toml::parse_error& e = parsed.error();
    r.errors.push_back({source, std::int64_t(e.source().begin.line), std::int64_t(e.source().begin.column), "",
                        "not valid TOML: " + std::string(e.description())});
    return r;
  }
  std::vector<Assigned> set;
  Walker{source, r.settings, set, r.errors}.walk(parsed.table(), "");
  check(r.settings, base, set, source, r.errors);
  std::stable_sort(r.errors.begin(), r.errors.end(), [](const Error& a, const Error& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return r;
}

ReadResult read_file(const std::string& path, const Settings& base) {
  const auto fail = [&](const char* why) {
    ReadResult r;
    r.settings = base;
    r.errors.push_back({path, 0, 0, "", why});
    return r;
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return fail("is a directory, not a settings file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open the settings file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return fail("cannot read the settings file");
  return read_text(text.str(), path, base);
}

}  // namespace heliest::settings

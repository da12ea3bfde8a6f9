#include "settings/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <type_traits>

namespace heliest::settings {

std::string format_real(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  // TOML: "1" would be an integer, "1e-06" is a float as it stands.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

namespace {

std::string row(const Eigen::Matrix3d& m, int i) {
  return "[" + format_real(m(i, 0)) + ", " + format_real(m(i, 1)) + ", " + format_real(m(i, 2)) + "]";
}

// A TOML basic string: quotes and backslashes escaped, control characters as \uXXXX.
std::string quoted(const std::string& v) {
  std::string out = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

// A display value, rounded to 10 significant digits: for the reader's eye only.
std::string short_number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

}  // namespace

std::string format_value(const Key& k, const Settings& s_in) {
  Settings s = s_in;  // the table's references are to a mutable Settings
  return std::visit(
      [&](auto ref) -> std::string {
        auto& v = ref(s);
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) return format_real(v);
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, Eigen::Vector3d>)
          return "[" + format_real(v(0)) + ", " + format_real(v(1)) + ", " + format_real(v(2)) + "]";
        else if constexpr (std::is_same_v<T, Eigen::Matrix3d>)
          return "[" + row(v, 0) + ", " + row(v, 1) + ", " + row(v, 2) + "]";
        else if constexpr (std::is_same_v<T, std::string>) return quoted(v);
        else if constexpr (std::is_same_v<T, FilterMode>) return quoted(to_string(v));
        else return std::to_string(v);  // the integers
      },
      k.ref);
}

std::string format_display(const Key& k, const Settings& s_in) {
  if (!k.display_unit) return std::string();
  Settings s = s_in;
  const double* v = nullptr;
  if (const auto* r = std::get_if<RealRef>(&k.ref)) v = &(*r)(s);
  if (!v) return std::string();
  return short_number(*v / k.display_scale) + " " + k.display_unit;
}

}  // namespace heliest::settings

#pragma once
// The one table of settings keys: for each, its TOML table and name, which part of the settings
// checks it, its type, unit, documented range and meaning, and where it lives in Settings. The
// reader, the writer and docs/settings.md are all generated from it.

#include <cstdint>
#include <variant>
#include <vector>

#include "settings/settings.hpp"

namespace heliest::settings {

/// Which validation covers a key: the library's check of that struct, or this layer's own checks.
enum class Part { attitude, translation, estimator, frames, magnetic };

using RealRef = double& (*)(Settings&);
using TimeRef = TimeUs& (*)(Settings&);
using U16Ref = std::uint16_t& (*)(Settings&);
using U32Ref = std::uint32_t& (*)(Settings&);
using BoolRef = bool& (*)(Settings&);
using Vec3Ref = Eigen::Vector3d& (*)(Settings&);
using Mat3Ref = Eigen::Matrix3d& (*)(Settings&);
using StringRef = std::string& (*)(Settings&);
using FilterRef = FilterMode& (*)(Settings&);
using Ref = std::variant<RealRef, TimeRef, U16Ref, U32Ref, BoolRef, Vec3Ref, Mat3Ref, StringRef, FilterRef>;

struct Key {
  const char* table;  ///< dotted TOML table: "attitude", "health.gps"
  const char* name;   ///< the struct member's name
  Part part;
  Ref ref;
  const char* unit;     ///< SI unit ("1": dimensionless; "us": integer microseconds; "": none)
  const char* range;    ///< the accepted values, as the checks enforce them
  const char* meaning;  ///< one sentence
  /// Optional unit for a reader's eye in comments and the doc: the value divided by display_scale.
  double display_scale = 0;
  const char* display_unit = nullptr;
};

/// Every key, in the order the writer prints them.
const std::vector<Key>& keys();
/// Every table, in order of first appearance in keys().
std::vector<const char*> tables();

/// "[table] name".
std::string key_label(const Key& k);

}  // namespace heliest::settings

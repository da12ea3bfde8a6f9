#include "fields.hpp"

#include <cstring>
#include <string>

#include <Eigen/Core>

namespace settings_test {

bool same(const Field& f, const Settings& a, const Settings& b) {
  void* pa = f.member(const_cast<Settings&>(a));
  void* pb = f.member(const_cast<Settings&>(b));
  switch (f.kind) {
    case Kind::real: return std::memcmp(pa, pb, sizeof(double)) == 0;
    case Kind::time_us: return *static_cast<std::int64_t*>(pa) == *static_cast<std::int64_t*>(pb);
    case Kind::u16: return *static_cast<std::uint16_t*>(pa) == *static_cast<std::uint16_t*>(pb);
    case Kind::u32: return *static_cast<std::uint32_t*>(pa) == *static_cast<std::uint32_t*>(pb);
    case Kind::boolean: return *static_cast<bool*>(pa) == *static_cast<bool*>(pb);
    case Kind::vec3: return std::memcmp(static_cast<Eigen::Vector3d*>(pa)->data(),
                                        static_cast<Eigen::Vector3d*>(pb)->data(), 3 * sizeof(double)) == 0;
    case Kind::mat3: return std::memcmp(static_cast<Eigen::Matrix3d*>(pa)->data(),
                                        static_cast<Eigen::Matrix3d*>(pb)->data(), 9 * sizeof(double)) == 0;
    case Kind::string: return *static_cast<std::string*>(pa) == *static_cast<std::string*>(pb);
    case Kind::filter:
      return *static_cast<heliest::FilterMode*>(pa) == *static_cast<heliest::FilterMode*>(pb);
  }
  return false;
}

bool all_same(const Settings& a, const Settings& b, std::string* which) {
  for (const Field& f : fields())
    if (!same(f, a, b)) {
      if (which) *which = std::string("[") + f.table + "] " + f.name;
      return false;
    }
  return true;
}

}  // namespace settings_test

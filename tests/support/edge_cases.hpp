#pragma once
// The one edge-case set of the typed property suites (Sophus/manif style): every argument where a
// formula of heliest changes branch or degenerates, on both sides, in the scalar under test.
//
//   0 and 1e-9                        the identity and a rotation far inside every series branch
//   each kernel threshold t_n         kernels::SeriesTraits<S>::threshold[n], n = 1..5 (series below,
//                                     closed form at and above), one ulp below and at the threshold
//   the quaternion exponential's      from_rotation_vector uses f1(a/2): the switch is at a = 2 t_1
//   rotation_vector's switch          n = |q_vec| = sin(a/2) < sqrt(eps): a = 2 asin(sqrt(eps))
//   near pi                           pi - 1e-3, pi - 1e-6 (double), where log's axis is ill-posed
//
// Values are angles (rad) or kernel arguments theta = |w| dt; each is a Scalar, so "one ulp below"
// means one ulp of that scalar.

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "heliest/common/constants.hpp"
#include "heliest/math/kernels.hpp"

namespace heliest::test {

struct EdgeCase {
  double value;      ///< the argument, exactly representable in the scalar under test
  std::string name;  ///< for failure messages
};

/// Kernel arguments theta: zero, tiny, and both sides of every f_n threshold.
template <typename S>
std::vector<EdgeCase> kernel_edge_cases() {
  std::vector<EdgeCase> v = {{0.0, "0"}, {double(S(1e-9)), "1e-9"}};
  for (int n = 1; n <= 5; ++n) {
    const S t = kernels::SeriesTraits<S>::threshold[n];
    v.push_back({double(std::nextafter(t, S(0))), "below t" + std::to_string(n)});
    v.push_back({double(t), "at t" + std::to_string(n)});
  }
  return v;
}

/// Rotation angles: the kernel set (each also a rotation angle), both sides of the quaternion
/// exponential's and logarithm's switches, and angles near pi.
template <typename S>
std::vector<EdgeCase> angle_edge_cases() {
  std::vector<EdgeCase> v = kernel_edge_cases<S>();
  const S exp_switch = S(2) * kernels::SeriesTraits<S>::threshold[1];
  v.push_back({double(std::nextafter(exp_switch, S(0))), "below exp switch"});
  v.push_back({double(exp_switch), "at exp switch"});
  const S log_switch = S(2) * std::asin(std::sqrt(std::numeric_limits<S>::epsilon()));
  v.push_back({double(log_switch * S(0.99)), "below log switch"});
  v.push_back({double(log_switch * S(1.01)), "above log switch"});
  v.push_back({double(S(pi - 1e-3)), "pi - 1e-3"});
  if (!std::is_same_v<S, float>) v.push_back({pi - 1e-6, "pi - 1e-6"});
  v.push_back({double(std::nextafter(S(pi), S(0))), "pi - 1 ulp"});
  return v;
}

}  // namespace heliest::test

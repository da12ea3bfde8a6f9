#pragma once
// The tests' random numbers: the simulator's xoshiro256** (heliest_support::Rng, seeded through
// splitmix64, Box-Muller normals), the project's one RNG, with the vector draws tests need on top.
// Seeded streams are the same on every platform and standard library, so a failing seed reproduces.

#include <cstdint>

#include <Eigen/Core>

#include "heliest_support/rng.hpp"

namespace heliest::test {

/// The one engine (include/heliest_support/rng.hpp, header-only: nothing of the simulator is linked).
using RngEngine = ::heliest_support::Rng;

class Rng : public RngEngine {
 public:
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) : RngEngine(seed, stream) {}
  Eigen::Vector3d normal3() { return {normal(), normal(), normal()}; }
  Eigen::Vector3d normal3(double sigma) { return sigma * normal3(); }
  /// A direction uniform on the unit sphere.
  Eigen::Vector3d unit3() { return normal3().normalized(); }
};

}  // namespace heliest::test

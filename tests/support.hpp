#pragma once
// Test support, the umbrella header: the one RNG (rng.hpp) and the scalar list and tolerances
// (scalars.hpp) of namespace heliest::test. The rest of tests/support/ is included by name:
// trajectory.hpp (analytic flight truth), attitude_world.hpp (attitude truth by integration),
// alloc_counter.hpp (the no-allocation check).

#include "heliest/common/constants.hpp"
#include "support/rng.hpp"
#include "support/scalars.hpp"

// A packed specimen made into a bonded rock (Section 2.1): every pair closer than lambda (R_a + R_b)
// is bonded with D_eq at its present distance, so the packed state is the zero-stress state.
#pragma once

#include "dem/parameters.hpp"
#include "dem/particles.hpp"
#include "dem/simulation.hpp"

#include <memory>

namespace dem {

// Bonds the packing, at rest, and returns the engine ready for a test.
std::unique_ptr<Simulation> make_bonded_simulation(Particles s, const Parameters& p);

}  // namespace dem

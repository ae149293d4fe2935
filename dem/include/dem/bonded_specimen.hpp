// A packed specimen made into a bonded rock (Section 2.1): every pair closer than lambda (R_a + R_b)
// is bonded with D_eq at its present distance, so the packed state is the zero-stress state.
#pragma once

#include "dem/parameters.hpp"
#include "dem/particles.hpp"
#include "dem/simulation.hpp"

#include <memory>

namespace dem {

// Bonds the packing, at rest, and returns the engine ready for a test; for test.type: brazilian the
// specimen cylinder is first turned into the disc that test loads (turn_disc_for_brazilian_test).
std::unique_ptr<Simulation> make_bonded_simulation(Particles s, const Parameters& p);

// The Brazilian test loads a disc across a diameter between the platens, which are normal to z:
// the packed cylinder (axis z, 0 <= z <= thickness) is turned so its axis lies along y, centred on
// y = 0, and the loaded diameter along z ((x, y, z) -> (x, z - t / 2, -y), a rotation about x).
void turn_disc_for_brazilian_test(Particles& s, double thickness);

}  // namespace dem

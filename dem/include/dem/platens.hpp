// The loading platens of a laboratory test (Sections 3.2, 4.4): two plane walls touching the lowest
// and highest sphere surfaces, rigid or deformable. Their contact with the spheres is sliding
// (frictionless or Coulomb, platens.friction), glued (the end spheres bonded to them, always in
// direct tension so that the interface cannot fail, Section 4.4) or bilateral (glued normal, no
// shear). Deformable platens (platens.type: fem) live above the engine (coupling/, with deal.II): the
// program passes a factory that turns a plane wall into a deformable platen by returning the hook
// that updates its surface.
#pragma once

#include "dem/parameters.hpp"
#include "dem/simulation.hpp"

#include <functional>
#include <memory>
#include <vector>

namespace dem {

using DeformablePlatenFactory =
    std::function<std::shared_ptr<ForceHook>(Simulation& sim, std::size_t wall, const Parameters& p)>;

struct Platens {
  std::size_t bottom = 0, top = 0;                // walls of the simulation
  std::vector<std::shared_ptr<ForceHook>> hooks;  // deformable platens' surface updates
};

// Adds the platens to `sim`; `mean_radius` sets the glue reach ((lambda - 1) times it). A test with
// platens.type: fem and no factory is an error.
Platens add_platens(Simulation& sim, const Parameters& p, double mean_radius,
                    const DeformablePlatenFactory& deformable = {});

// Platen separation (m): the specimen's current height between the two walls.
inline double platen_gap(const Simulation& sim, const Platens& platens) {
  return sim.walls()[platens.top].point.z() - sim.walls()[platens.bottom].point.z();
}

}  // namespace dem

#include "dem/bonded_specimen.hpp"

#include "dem/effects.hpp"

namespace dem {

std::unique_ptr<Simulation> make_bonded_simulation(Particles s, const Parameters& p) {
  s.velocity.assign(s.size(), Vec3::Zero());
  s.angular_velocity.assign(s.size(), Vec3::Zero());
  s.reference_position = s.position;
  ContactList bonds = bond_within_interaction_range(p.contact, s);
  effects_on_bonded(p, s, bonds);  // dem/effects.hpp: stage "bonded"
  return std::make_unique<Simulation>(std::move(s), std::move(bonds), p);
}

}  // namespace dem

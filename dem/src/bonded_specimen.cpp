#include "dem/bonded_specimen.hpp"

#include "dem/effects.hpp"
#include "dem/test_protocol.hpp"

namespace dem {

void turn_disc_for_brazilian_test(Particles& s, double thickness) {
  for (Vec3& x : s.position) x = Vec3(x.x(), x.z() - 0.5 * thickness, -x.y());
}

std::unique_ptr<Simulation> make_bonded_simulation(Particles s, const Parameters& p) {
  if (test_protocol(p.test.type).setup == SpecimenSetup::brazilian_disc) turn_disc_for_brazilian_test(s, p.specimen.height);
  s.velocity.assign(s.size(), Vec3::Zero());
  s.angular_velocity.assign(s.size(), Vec3::Zero());
  s.reference_position = s.position;
  ContactList bonds = bond_within_interaction_range(p.contact, s);
  effects_on_bonded(p, s, bonds);  // dem/effects.hpp: stage "bonded"
  return std::make_unique<Simulation>(std::move(s), std::move(bonds), p);
}

}  // namespace dem

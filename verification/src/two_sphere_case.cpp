#include "verification/two_sphere_case.hpp"

#include "dem/contact_law.hpp"
#include "dem/contact_list.hpp"
#include "dem/simulation.hpp"

#include <cmath>
#include <memory>

namespace verification {

namespace {

// Two equal bonded spheres along x at 2.1 R, both prescribed; damping off.
std::unique_ptr<dem::Simulation> bonded_pair(dem::Parameters p, double r) {
  p.integration.local_damping = 0.0;
  p.contact.damping_normal = p.contact.damping_shear = 0.0;
  dem::Particles s;
  s.resize(2);
  s.position[0] = dem::Vec3::Zero();
  s.position[1] = dem::Vec3(2.1 * r, 0, 0);
  s.radius = {r, r};
  s.set_masses(p.specimen.density, 1.0);
  s.prescribed = {1, 1};
  s.reference_position = s.position;
  dem::ContactList c = dem::bond_within_interaction_range(p.contact, s);
  auto sim = std::make_unique<dem::Simulation>(std::move(s), std::move(c), p);
  sim->set_time_step(1e-8);
  return sim;
}

// Moves sphere 1 by d over 100 steps, then one step at rest; returns the force on sphere 1.
dem::Vec3 displace(dem::Simulation& sim, const dem::Vec3& d) {
  sim.particles().velocity[1] = d / (100.0 * sim.time_step());
  sim.run(100);
  sim.particles().velocity[1].setZero();
  sim.step();
  return sim.particles().force[1];
}

}  // namespace

TwoSphereResult two_sphere_case(const dem::Parameters& p) {
  TwoSphereResult r;
  r.radius = 0.7e-3;
  r.equilibrium_distance = 2.1 * r.radius;
  const double kn = dem::normal_stiffness(p.contact.E_c, r.equilibrium_distance);
  {
    auto sim = bonded_pair(p, r.radius);
    const double d = 1e-4 * r.radius;
    r.normal_stiffness = displace(*sim, dem::Vec3(-d, 0, 0)).x() / d;
  }
  {
    auto sim = bonded_pair(p, r.radius);
    const double d = 1e-6 * r.radius;  // small: the shear law is incremental on a turning normal
    r.shear_stiffness = -displace(*sim, dem::Vec3(0, d, 0)).y() / d;
  }
  {
    auto sim = bonded_pair(p, r.radius);
    const double limit = p.contact.tensile_strength * dem::contact_area(r.radius, r.radius);
    // To 99.9% of the limit in one move, then in steps of 1e-5 of it.
    r.tensile_break_force = -displace(*sim, dem::Vec3(0.999 * limit / kn, 0, 0)).x();
    const double step = 1e-5 * limit / kn;
    r.break_step_force = kn * step;
    for (int k = 0; k < 1000 && sim->n_bonds() == 1; ++k) {
      const double f = -displace(*sim, dem::Vec3(step, 0, 0)).x();  // tension pulls sphere 1 back
      if (sim->n_bonds() == 1) r.tensile_break_force = f;
    }
  }
  return r;
}

}  // namespace verification

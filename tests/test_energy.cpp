// Energy conservation of the undamped, unbroken bonded assembly: leapfrog with the incremental shear
// law must not drift.
#include "dem/contact_list.hpp"
#include "dem/packing.hpp"
#include "dem/random.hpp"
#include "dem/simulation.hpp"

#include <gtest/gtest.h>

using namespace dem;

TEST(Energy, TotalEnergyDriftBelowBoundOver1e4Steps) {
  Particles s = fcc_block(0.5e-3, 4, 4, 4);
  // Perturb positions so the lattice is not symmetric and rotations are excited.
  Random rng(7);
  for (Vec3& x : s.position) x += 1e-6 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  s.set_masses(2650, 1);
  Parameters p;
  p.integration.local_damping = 0.0;
  p.contact.tensile_strength = 1e12;  // no failure
  p.contact.cohesion = 1e12;
  ContactList c = bond_within_interaction_range(p.contact, s);
  Simulation sim(std::move(s), std::move(c), p);
  Particles& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    q.velocity[i] = 1e-3 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    q.angular_velocity[i] = 1.0 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  }
  // Kinetic energy is at half steps and spring energy at full steps: compare window means.
  auto window_mean = [&](int n) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      sim.step();
      sum += sim.energy().total();
    }
    return sum / n;
  };
  const double e0 = window_mean(500);
  sim.run(9000);
  const double e1 = window_mean(500);
  EXPECT_EQ(sim.n_failures(FailureMode::tensile) + sim.n_failures(FailureMode::shear), 0);
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-3);
}

// The vectorised intact-bond kernel (dem/intact_bond_kernel.hpp) is a fast path of the contact
// law: a simulation with it must follow the one that runs the full law on every contact to
// round-off, with and without bond failures, and must send every contact it cannot finish (failing,
// broken, rotating fast) to the full law.
#include "dem/contact_list.hpp"
#include "dem/packing.hpp"
#include "dem/random.hpp"
#include "dem/simulation.hpp"
#include "small_specimen.hpp"

#include <gtest/gtest.h>

using namespace dem;

namespace {

// The small bonded specimen with every sphere moving: random velocities and spins of the given
// size excite stretching, shear, rolling and twisting of every bond.
Simulation shaken(const Parameters& p, bool kernel, double speed, double spin) {
  Particles s = test_support::small_packing();
  ContactList c = bond_within_interaction_range(p.contact, s);
  Simulation sim(std::move(s), std::move(c), p);
  sim.set_intact_bond_kernel(kernel);
  Random rng(11);
  Particles& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    q.velocity[i] = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    q.angular_velocity[i] = spin * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  }
  return sim;
}

// The shaken specimen with the given bond strengths (Pa), run `steps` steps with and without the
// kernel. No local damping: its sign(v) switch turns a round-off difference in a velocity near
// zero into a force difference of alpha |F|, and the trajectories would part for that reason.
struct FastAndFull {
  Simulation fast, full;
};
FastAndFull run_both(double tensile_strength, double cohesion, double speed, double spin, int steps) {
  Parameters p = test_support::small_specimen();
  p.integration.local_damping = 0.0;
  p.contact.tensile_strength = tensile_strength;
  p.contact.cohesion = cohesion;
  FastAndFull r{shaken(p, true, speed, spin), shaken(p, false, speed, spin)};
  r.fast.run(steps);
  r.full.run(steps);
  return r;
}

double max_relative_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double scale = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) scale = std::max(scale, b[i].norm());
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return scale > 0.0 ? worst / scale : worst;
}

}  // namespace

TEST(IntactBondKernel, FollowsTheFullLawWithoutFailure) {
  const auto [fast, full] = run_both(1e12, 1e12, 1e-3, 1.0, 500);
  // The paths differ in the order of a few floating-point operations. Positions agree to
  // round-off (measured 1.2e-15). Forces are K_n (D_eq - d): one ulp of the centre distance d
  // (1.4 mm) is K_n d 1.1e-16 ~ 2e-11 N against contact forces of ~1e-4 N, so forces, and the
  // shear displacements and torques that follow them, agree to ~1e-7 (measured 1.5e-7); a wrong
  // term in the kernel would show at order one.
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-12);
  EXPECT_LT(max_relative_difference(fast.contacts().shear_displacement, full.contacts().shear_displacement), 2e-6);
  EXPECT_LT(max_relative_difference(fast.contacts().force_on_b, full.contacts().force_on_b), 2e-6);
  EXPECT_LT(max_relative_difference(fast.particles().torque, full.particles().torque), 2e-6);
}

TEST(IntactBondKernel, HandsFailuresToTheFullLaw) {
  // Weak bonds pulled apart fast: bonds break in tension and in shear during the run, and the
  // broken contacts slide; each failure is the full law's, found by the kernel's strength tests.
  const auto [fast, full] = run_both(2e6, 5e6, 0.5, 1.0, 300);
  ASSERT_GT(full.n_failures(FailureMode::tensile), 10);
  ASSERT_GT(full.n_failures(FailureMode::shear), 10);
  EXPECT_EQ(fast.n_failures(FailureMode::tensile), full.n_failures(FailureMode::tensile));
  EXPECT_EQ(fast.n_failures(FailureMode::shear), full.n_failures(FailureMode::shear));
  EXPECT_EQ(fast.contacts().count(BondState::bonded), full.contacts().count(BondState::bonded));
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-10);
}

TEST(IntactBondKernel, HandsFastRotationsToTheFullLaw) {
  // Spins of up to 3 x 10^6 rad/s twist contacts by up to 0.08 rad per step and relative speeds of
  // up to 20 m/s turn their normals by up to 4e-4 rad per step, past the kernel's small-angle
  // limits (1e-4 rad): those contacts go to the full law's exact rotations; had the kernel kept them,
  // its series would be off by theta^4 / 24 ~ 2e-6 per step.
  const auto [fast, full] = run_both(1e12, 1e12, 20.0, 3e6, 20);
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-12);
  EXPECT_LT(max_relative_difference(fast.contacts().shear_displacement, full.contacts().shear_displacement), 1e-9);
  EXPECT_LT(max_relative_difference(fast.particles().angular_velocity, full.particles().angular_velocity), 1e-9);
}

// The vectorised contact kernel (dem/contact_kernel.hpp) is a fast path of the contact law: a
// simulation with it must follow the one that runs the full law on every contact to round-off,
// with and without bond failures; a broken contact it finishes (pressed, sliding, opened) must get
// the full law's force and history; and every contact it cannot finish (failing, changing state,
// rotating fast) must go to the full law.
#include "dem/contact_kernel.hpp"
#include "dem/contact_list.hpp"
#include "dem/effects.hpp"
#include "dem/packing.hpp"
#include "dem/random.hpp"
#include "dem/simulation.hpp"
#include "small_specimen.hpp"

#include <gtest/gtest.h>

#include <optional>

using namespace dem;

namespace {

// The small bonded specimen with every sphere moving: random velocities and spins of the given
// size excite stretching, shear, rolling and twisting of every bond.
// The input's effects act on the bonds as a specimen's do (effects_on_bonded).
Simulation shaken(const Parameters& p, bool kernel, double speed, double spin) {
  Particles s = test_support::small_packing();
  ContactList c = bond_within_interaction_range(p.contact, s);
  effects_on_bonded(p, s, c);
  Simulation sim(std::move(s), std::move(c), p);
  sim.set_contact_kernel(kernel);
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
FastAndFull run_both(double tensile_strength, double cohesion, double speed, double spin, int steps,
                     double bond_moments = 0.0) {
  Parameters p = test_support::small_specimen();
  p.integration.local_damping = 0.0;
  // Effect bond_moments: bending and twisting springs of beta times a beam of the bond's section.
  if (bond_moments > 0.0)
    for (const char* key : {"bond_moments.bending_stiffness_factor", "bond_moments.twisting_stiffness_factor"})
      p.effects[key] = bond_moments;
  p.contact.tensile_strength = tensile_strength;
  p.contact.cohesion = cohesion;
  FastAndFull r{shaken(p, true, speed, spin), shaken(p, false, speed, spin)};
  r.fast.run(steps);
  r.full.run(steps);
  return r;
}

// One step of `full` (the full law on every contact) that does not rebuild the neighbour list, so
// that contact k is the same pair before and after it, and the kernel run on a copy of the list
// from the state before that step: the copy after the kernel, its flags and the settings used.
// Empty when 50 steps in a row rebuilt the list.
struct KernelStep {
  ContactList fast;
  std::vector<std::uint8_t> flagged;
  ContactKernelSettings settings;
};
std::optional<KernelStep> kernel_beside_a_full_law_step(Simulation& full, const Parameters& p, bool bond_moments) {
  for (int tries = 0; tries < 50; ++tries) {
    const Particles before = full.particles();
    KernelStep k{full.contacts(), {}, {}};
    const std::int64_t rebuilds = full.n_neighbour_rebuilds();
    full.step();
    if (full.n_neighbour_rebuilds() != rebuilds) continue;
    k.settings.dt = full.time_step();
    k.settings.overlap_limit = p.integration.overlap_limit;
    k.settings.release_factor = new_contact_distance_factor(p.contact);
    k.settings.bond_moments = bond_moments;
    k.flagged.assign(k.fast.size(), 0);
    contact_kernel_forces(before, k.fast, 0, static_cast<std::int64_t>(k.fast.size()), k.settings, k.flagged.data());
    return k;
  }
  return std::nullopt;
}

double max_relative_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double scale = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) scale = std::max(scale, b[i].norm());
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return scale > 0.0 ? worst / scale : worst;
}

}  // namespace

TEST(ContactKernel, FollowsTheFullLawWithoutFailure) {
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

TEST(ContactKernel, HandsFailuresToTheFullLaw) {
  // Weak bonds pulled apart fast: bonds break in tension and in shear during the run, and the
  // broken contacts slide; each failure is the full law's, found by the kernel's strength tests.
  const auto [fast, full] = run_both(2e6, 5e6, 0.5, 1.0, 300);
  ASSERT_GT(full.n_failures(FailureMode::tensile), 10);
  ASSERT_GT(full.n_failures(FailureMode::shear), 10);
  EXPECT_EQ(fast.n_failures(FailureMode::tensile), full.n_failures(FailureMode::tensile));
  EXPECT_EQ(fast.n_failures(FailureMode::shear), full.n_failures(FailureMode::shear));
  // A tension-broken contact's first slip (Sec. 5, stage III) and an opened contact's release are
  // changes of state the kernel hands over, as it does a failure.
  ASSERT_GT(full.n_failures(FailureMode::residual), 10);
  EXPECT_EQ(fast.n_failures(FailureMode::residual), full.n_failures(FailureMode::residual));
  for (const BondState st : {BondState::bonded, BondState::cohesionless, BondState::residual, BondState::separated})
    EXPECT_EQ(fast.contacts().count(st), full.contacts().count(st)) << static_cast<int>(st);
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-10);
}

// With bond moments (stop 39: the kernel advances them; before, such runs took the full law on every
// contact): the same agreement, the moments included. The spheres spin at up to 1 rad/s against
// each other, so the springs carry moments of order k_b * 1e-5 rad, and the torques they exert
// count as much as the shear forces' (Eq. 3).
TEST(ContactKernel, FollowsTheFullLawWithBondMoments) {
  const auto [fast, full] = run_both(1e12, 1e12, 1e-3, 1.0, 500, 1.0);
  ASSERT_TRUE(full.contacts().bond_moment_springs);
  double largest = 0.0;
  for (const Vec3& m : full.contacts().bond_moment) largest = std::max(largest, m.norm());
  ASSERT_GT(largest, 0.0);
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-12);
  EXPECT_LT(max_relative_difference(fast.contacts().bond_moment, full.contacts().bond_moment), 2e-6);
  EXPECT_LT(max_relative_difference(fast.contacts().force_on_b, full.contacts().force_on_b), 2e-6);
  EXPECT_LT(max_relative_difference(fast.particles().torque, full.particles().torque), 2e-6);
}

// Weak bonds with moment springs shaken apart: the moments' rim loads (Eqs. 4-5 at the rim of A_c)
// break bonds besides the forces; the kernel hands each failure to the full law, so both paths
// break the same bonds, in tension and in shear, and the broken contacts carry no bond moment.
TEST(ContactKernel, HandsBondMomentFailuresToTheFullLaw) {
  const auto [fast, full] = run_both(2e6, 5e6, 0.5, 1.0, 300, 1.0);
  std::printf("failures with bond moments: %d tensile, %d shear\n", static_cast<int>(full.n_failures(FailureMode::tensile)),
              static_cast<int>(full.n_failures(FailureMode::shear)));
  ASSERT_GT(full.n_failures(FailureMode::tensile), 10);
  ASSERT_GT(full.n_failures(FailureMode::shear), 5);
  EXPECT_EQ(fast.n_failures(FailureMode::tensile), full.n_failures(FailureMode::tensile));
  EXPECT_EQ(fast.n_failures(FailureMode::shear), full.n_failures(FailureMode::shear));
  for (const BondState st : {BondState::bonded, BondState::cohesionless, BondState::residual, BondState::separated})
    EXPECT_EQ(fast.contacts().count(st), full.contacts().count(st)) << static_cast<int>(st);
  const ContactList& c = fast.contacts();
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.state[k] != BondState::bonded) {
      ASSERT_EQ(c.bond_moment[k], Vec3::Zero()) << "contact " << k;
    }
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-10);
}

// One step of bonds with moment springs from the same state: the kernel called on the list, and
// the full law. The kernel must finish most bonds (a kernel that flagged them all would pass the
// tests above), each with the full law's force and moment to round-off, and a bond whose rim load
// reaches its strength must be flagged although its forces alone are within it.
TEST(ContactKernel, FinishesBondsWithMomentsAsTheFullLawDoes) {
  Parameters p = test_support::small_specimen();
  p.integration.local_damping = 0.0;
  p.effects["bond_moments.bending_stiffness_factor"] = 1.0;
  p.effects["bond_moments.twisting_stiffness_factor"] = 1.0;
  Simulation full = shaken(p, false, 1e-3, 1.0);
  full.run(200);
  {
    auto step = kernel_beside_a_full_law_step(full, p, true);
    ASSERT_TRUE(step) << "every step rebuilt the neighbour list";
    const ContactList& fast = step->fast;
    const std::vector<std::uint8_t>& flagged = step->flagged;
    ContactKernelSettings settings = step->settings;
    const ContactList& law = full.contacts();
    int bonds = 0, finished = 0;
    double largest = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < law.size(); ++k) largest = std::max(largest, law.bond_moment[k].norm());
    for (std::size_t k = 0; k < law.size(); ++k) {
      if (fast.state[k] != BondState::bonded) continue;
      ++bonds;
      if (flagged[k]) continue;
      ++finished;
      const double dm = (fast.bond_moment[k] - law.bond_moment[k]).norm() / largest;
      const double df = (fast.force_on_b[k] - law.force_on_b[k]).norm() / (law.force_on_b[k].norm() + 1e-12);
      worst = std::max(worst, dm);
      EXPECT_LT(dm, 1e-9) << "contact " << k;
      EXPECT_LT(df, 1e-6) << "contact " << k;
    }
    EXPECT_GT(finished, 0.95 * bonds);
    std::printf("bonds %d, finished by the kernel %d; worst moment difference %.3g of the largest moment\n", bonds,
                finished, worst);

    // The bond whose bending moment's rim load most exceeds its compression, its tensile limit T A_c
    // set between its normal force's pull and that plus the rim load: the forces alone pass Eq. 4,
    // the rim does not.
    ContactList rim = full.contacts();
    const Particles now = full.particles();
    const auto pull_with_rim = [&](std::size_t k) {  // -F_n + the rim load, and -F_n alone
      const Vec3 m = rim.bond_moment[k], n = rim.normal[k];
      const double fn = rim.kn(k) * (rim.equilibrium_distance[k] - (now.position[rim.b[k]] - now.position[rim.a[k]]).norm());
      return std::make_pair(-fn + 4.0 * rim.rim_moment_factor[k] * (m - m.dot(n) * n).norm(), -fn);
    };
    std::size_t most = 0;
    for (std::size_t k = 0; k < rim.size(); ++k)
      if (rim.state[k] == BondState::bonded && pull_with_rim(k).first > pull_with_rim(most).first) most = k;
    const auto [with_rim, alone] = pull_with_rim(most);
    ASSERT_GT(with_rim, std::max(0.0, alone));
    rim.tensile_force_limit[most] = 0.5 * (std::max(0.0, alone) + with_rim);
    rim.cohesion_force[most] = 1e12;
    std::vector<std::uint8_t> flagged_rim(rim.size());
    contact_kernel_forces(now, rim, 0, static_cast<std::int64_t>(rim.size()), settings, flagged_rim.data());
    EXPECT_TRUE(flagged_rim[most]);
    settings.bond_moments = false;  // without the moments' rim loads the same bond passes
    ContactList no_rim = full.contacts();
    no_rim.tensile_force_limit[most] = rim.tensile_force_limit[most];
    no_rim.cohesion_force[most] = 1e12;
    contact_kernel_forces(now, no_rim, 0, static_cast<std::int64_t>(no_rim.size()), settings, flagged_rim.data());
    EXPECT_FALSE(flagged_rim[most]);
  }
}

TEST(ContactKernel, HandsFastRotationsToTheFullLaw) {
  // Spins of up to 3 x 10^6 rad/s twist contacts by up to 0.08 rad per step and relative speeds of
  // up to 20 m/s turn their normals by up to 4e-4 rad per step, past the kernel's small-angle
  // limits (1e-4 rad): those contacts go to the full law's exact rotations; had the kernel kept them,
  // its series would be off by theta^4 / 24 ~ 2e-6 per step.
  const auto [fast, full] = run_both(1e12, 1e12, 20.0, 3e6, 20);
  EXPECT_LT(max_relative_difference(fast.particles().position, full.particles().position), 1e-12);
  EXPECT_LT(max_relative_difference(fast.contacts().shear_displacement, full.contacts().shear_displacement), 1e-9);
  EXPECT_LT(max_relative_difference(fast.particles().angular_velocity, full.particles().angular_velocity), 1e-9);
}

TEST(ContactKernel, FinishesBrokenContactsAsTheFullLawDoes) {
  // Weak bonds shaken apart under the full law, then one step from the same state twice: the
  // kernel called on the list, and the full law (a simulation without the kernel). Of the contacts
  // the kernel finished, the broken ones must match the full law's force, moment direction and
  // shear displacement to round-off and keep its state; those it flagged are the full law's anyway.
  Parameters p = test_support::small_specimen();
  p.integration.local_damping = 0.0;
  p.contact.tensile_strength = 2e6;
  p.contact.cohesion = 5e6;
  Simulation full = shaken(p, false, 0.2, 1.0);
  full.run(300);
  {
    const auto step = kernel_beside_a_full_law_step(full, p, false);
    ASSERT_TRUE(step) << "every step rebuilt the neighbour list";
    const ContactList& fast = step->fast;
    const std::vector<std::uint8_t>& flagged = step->flagged;
    const ContactList& law = full.contacts();
    double worst = 0.0;  // the largest difference, in units of the round-off bound below
    int pressed = 0, sliding = 0, opened = 0, separated = 0, flagged_broken = 0;
    for (std::size_t k = 0; k < law.size(); ++k) {
      const BondState entered = fast.state[k];
      if (entered == BondState::bonded) continue;
      if (flagged[k]) {
        flagged_broken += entered != BondState::separated;
        continue;
      }
      ASSERT_EQ(law.state[k], entered) << "contact " << k;
      ASSERT_EQ(law.failure[k], FailureMode::none) << "contact " << k;
      // Round-off: the two paths may differ by an ulp or so in the centre distance d, which F_n =
      // K_n (D_eq - d) turns into K_n D_eq 2.2e-16 (the cancellation makes it large against a small
      // force), and a sliding contact's shear force, held at F_n tan(phi), inherits it; bound: 16
      // such ulps plus 1e-12 of the force itself. A wrong term would show at order one.
      const double bound = 16.0 * law.kn(k) * law.equilibrium_distance[k] * 2.2e-16;
      const double f = law.force_on_b[k].norm();
      const double df = (fast.force_on_b[k] - law.force_on_b[k]).norm() / (bound + 1e-12 * f);
      const double dm = (fast.moment_direction[k] - law.moment_direction[k]).norm() / (bound + 1e-12 * f);
      const double du = law.ks(k) * (fast.shear_displacement[k] - law.shear_displacement[k]).norm() /
                        (bound + 1e-12 * law.ks(k) * law.shear_displacement[k].norm());
      worst = std::max({worst, df, dm, du});
      EXPECT_LT(df, 1.0) << "contact " << k;
      EXPECT_LT(dm, 1.0) << "contact " << k;
      EXPECT_LT(du, 1.0) << "contact " << k;
      if (entered == BondState::separated) {
        ++separated;
        EXPECT_EQ(fast.force_on_b[k], Vec3::Zero());
      } else if (law.normal_force(k) <= 0.0) {
        ++opened;
        EXPECT_EQ(fast.shear_displacement[k], Vec3::Zero());
      } else if (law.shear_displacement[k].norm() * law.ks(k) >= (1.0 - 1e-12) * law.normal_force(k) * law.tan_phi(k)) {
        ++sliding;
      } else {
        ++pressed;
      }
    }
    // Every kind of broken contact occurs and the kernel finished some of each (a kernel that
    // flagged them all would make this test pass without testing anything).
    EXPECT_GT(pressed, 20);
    EXPECT_GT(sliding, 5);
    EXPECT_GT(opened, 20);
    EXPECT_GT(separated, 20);
    std::printf("finished by the kernel: %d pressed, %d sliding, %d opened, %d separated; flagged broken %d; "
                "worst difference %.3g of the round-off bound\n",
                pressed, sliding, opened, separated, flagged_broken, worst);
  }
}

TEST(ContactKernel, HandsAnOpenedContactPastItsReleaseDistanceToTheFullLaw) {
  // Pairs of 1 mm spheres, each a tension-broken contact with D_eq 2.2 mm, at rest, at centre
  // distances from pressed to beyond the release distance max(D_eq, lambda (R_A + R_B)) = 3 mm
  // (lambda 1.5). Opened below it, the kernel finishes the contact with no force; beyond it, the
  // contact becomes a separated pair (Sec. 2.1), a change of state the full law makes. Pressed, it
  // pushes B away along n (Eq. 1).
  Parameters p = test_support::small_specimen();
  p.contact.interaction_range = 1.5;
  const std::vector<double> distances{2.1e-3, 2.5e-3, 2.99e-3, 3.01e-3, 3.5e-3, 2.0e-3, 2.15e-3, 4e-3, 2.9e-3};
  Particles s;
  s.resize(2 * distances.size());
  ContactList c;
  for (std::size_t i = 0; i < distances.size(); ++i) {
    s.radius[2 * i] = s.radius[2 * i + 1] = 1e-3;
    s.position[2 * i] = Vec3(0.0, 0.01 * i, 0.0);
    s.position[2 * i + 1] = Vec3(distances[i], 0.01 * i, 0.0);
    c.add(p.contact, s, static_cast<std::int32_t>(2 * i), static_cast<std::int32_t>(2 * i + 1), 2.2e-3,
          BondState::cohesionless);
  }
  ContactKernelSettings settings;
  settings.dt = 1e-8;
  settings.overlap_limit = p.integration.overlap_limit;
  settings.release_factor = new_contact_distance_factor(p.contact);
  std::vector<std::uint8_t> flagged(c.size());
  contact_kernel_forces(s, c, 0, static_cast<std::int64_t>(c.size()), settings, flagged.data());
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const double d = distances[k];
    EXPECT_EQ(flagged[k] != 0, d > 3e-3) << "d " << d;
    if (d > 2.2e-3 && d <= 3e-3) EXPECT_EQ(c.force_on_b[k], Vec3::Zero()) << "d " << d;
    if (d < 2.2e-3) EXPECT_NEAR(c.force_on_b[k].x(), c.kn(k) * (2.2e-3 - d), 1e-12 * c.kn(k) * 2.2e-3) << "d " << d;
  }
}

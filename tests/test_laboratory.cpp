// Laboratory tests of Sections 3.1, 3.2 and 4.4 on a small bonded specimen: membrane resultant,
// hydrostatic confinement, triaxial and direct tension.
#include "dem/laboratory_test.hpp"
#include "small_specimen.hpp"
#include "dem/membrane.hpp"
#include "dem/packing.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

using namespace dem;
using test_support::small_specimen;

namespace {

const Particles& packing() { return test_support::small_packing(); }

// The default 2500-sphere specimen, for statistics that 300 spheres cannot give.
const Particles& default_packing() {
  static const Particles s = random_packing(Parameters{});
  return s;
}

}  // namespace

TEST(Membrane, ForceMagnitudesSumToPressureTimesLateralAreaWithoutTorque) {
  const Parameters p = small_specimen();
  auto sim = make_bonded_simulation(packing(), p);
  const double area = 2.0 * pi * 4e-3 * 16e-3;
  auto m = std::make_shared<Membrane>(10e6, area, 50, false);
  sim->add_hook(m);
  sim->step();
  ASSERT_GT(m->boundary().size(), 50u);
  EXPECT_NEAR(m->force_magnitude_sum(), 10e6 * area, 1e-12 * 10e6 * area);  // Eq. 6 summed
  EXPECT_LT(std::abs(m->axial_torque()), 1e-12 * 10e6 * area * 4e-3);
  // Radial forces nearly balance over the whole surface; the rest is the packing's asymmetry.
  EXPECT_LT(m->net_force().norm(), 0.05 * m->force_magnitude_sum());
  // Every boundary sphere is near the lateral surface.
  for (const std::int32_t i : m->boundary()) {
    const Vec3& x = sim->particles().position[i];
    EXPECT_GT(std::hypot(x.x(), x.y()) + sim->particles().radius[i], 4e-3 - 4.0 * 0.7e-3);
  }
}

TEST(Hydrostatic, ConfinementGivesEqualPrincipalStressesAndBalancedPlatens) {
  Parameters p;
  p.test.type = TestKind::hydrostatic;
  p.test.confining_pressure = 10e6;
  auto sim = make_bonded_simulation(default_packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "confined");
  const HistoryRow& last = r.history.back();
  EXPECT_NEAR(last.stress_top / 10e6, 1.0, 0.01);  // the 1% platen balance that ends the stage
  EXPECT_NEAR(last.stress_bottom / 10e6, 1.0, 0.01);
  EXPECT_GT(last.volumetric_strain, 0.0);
  // Average stress of the inner spheres, two diameters clear of the membrane (whose forces act at
  // the sphere centres) and of the platens: principal values equal within 10%.
  const Particles& s = sim->particles();
  std::vector<char> inner(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i)
    inner[i] = std::hypot(s.position[i].x(), s.position[i].y()) < 5.2e-3 && std::abs(s.position[i].z() - 16e-3) < 13e-3;
  const Eigen::Matrix3d sigma = average_stress(*sim, inner, 1.0);
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sigma).eigenvalues();
  EXPECT_LT(ev.maxCoeff(), 0.0);  // all compressive
  EXPECT_NEAR(ev.maxCoeff() / ev.minCoeff(), 1.0, 0.10) << "principal stresses " << ev.transpose();
}

TEST(Hydrostatic, ServoControlledLateralWallHoldsThePressure) {
  Parameters p = small_specimen();
  p.test.type = TestKind::hydrostatic;
  p.test.confining_pressure = 10e6;
  p.test.lateral_boundary = LateralBoundary::servo_wall;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "confined");
  EXPECT_EQ(r.membrane_particles, 0u);
  const Wall& wall = sim->walls().back();
  ASSERT_EQ(wall.shape, WallShape::cylinder);
  const double h = sim->walls()[1].point.z() - sim->walls()[0].point.z();
  const double wall_stress = wall.normal_force_sum / (2.0 * pi * wall.radius * h);
  EXPECT_NEAR(wall_stress / 10e6, 1.0, 0.02);
  const HistoryRow& last = r.history.back();
  EXPECT_NEAR(last.stress_top / 10e6, 1.0, 0.01);
  EXPECT_NEAR(last.stress_bottom / 10e6, 1.0, 0.01);
  EXPECT_GT(last.volumetric_strain, 0.0);
  EXPECT_LT(last.lateral_strain, 0.0);  // pushed in
  // The wall presses only: no net lateral force, no torque about the axis.
  EXPECT_LT(std::hypot(wall.force_on_wall.x(), wall.force_on_wall.y()), 0.05 * wall.normal_force_sum);
}

TEST(Incremental, EveryAcceptedIncrementHasBalancedPlatens) {
  // Section 3.2: an increment is accepted once the top and bottom platen stresses differ by less
  // than the tolerance; every history row is taken at an acceptance.
  Parameters p = small_specimen();
  p.test.loading = LoadingMode::incremental;
  p.test.max_strain = 2e-3;
  p.test.balance_tolerance = 0.01;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  ASSERT_GT(r.increments, 20);
  EXPECT_EQ(r.unbalanced_increments, 0);
  int rows = 0;
  for (const HistoryRow& row : r.history) {
    if (row.stage != 1) continue;
    ++rows;
    const double mean = 0.5 * (row.stress_top + row.stress_bottom);
    EXPECT_LT(std::abs(row.stress_top - row.stress_bottom), 0.01 * std::abs(mean)) << "step " << row.step;
  }
  EXPECT_EQ(rows, r.increments);
  EXPECT_GT(r.macro.E_tangent, 20e9);
}

TEST(Triaxial, ConfinementRaisesStrength) {
  Parameters p = small_specimen();
  auto a = make_bonded_simulation(packing(), p);
  const TestResult ru = run_laboratory_test(*a, p);
  p.test.type = TestKind::triaxial;
  p.test.confining_pressure = 20e6;
  auto b = make_bonded_simulation(packing(), p);
  const TestResult rt = run_laboratory_test(*b, p);
  EXPECT_GT(rt.confinement_steps, 0);
  EXPECT_GT(rt.peak_deviator, ru.macro.peak_stress);  // pressure-dependent strength (Fig. 11)
  EXPECT_NEAR(rt.macro.peak_stress - rt.peak_deviator, 20e6, 1.0);
  EXPECT_GT(rt.membrane_gained + rt.membrane_lost, 0);  // the boundary set follows the bulging
}

TEST(Tension, GluedPlatensFailTheSpecimenByTensileBreaks) {
  Parameters p = small_specimen();
  p.test.type = TestKind::tension;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "post_peak");
  EXPECT_GT(r.tensile_strength, 1e6);
  EXPECT_LT(r.tensile_strength, 34.2e6);  // below the contact strength T
  EXPECT_GT(sim->n_failures(FailureMode::tensile), 10 * std::max<std::int64_t>(1, sim->n_failures(FailureMode::shear)));
}

TEST(Triaxial, ServoWallKeepsTheConfinementDuringAxialLoading) {
  Parameters p = small_specimen();
  p.test.type = TestKind::triaxial;
  p.test.confining_pressure = 20e6;
  p.test.lateral_boundary = LateralBoundary::servo_wall;
  p.test.max_strain = 3e-3;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_GT(r.peak_deviator, 50e6);
  const Wall& wall = sim->walls().back();
  const double h = sim->walls()[1].point.z() - sim->walls()[0].point.z();
  EXPECT_NEAR(wall.normal_force_sum / (2.0 * pi * wall.radius * h) / 20e6, 1.0, 0.05);
  EXPECT_GT(wall.radius, 4e-3);  // the specimen dilates under the deviator
}

// Continuum references with steel platens (verification/continuum_cases) against closed forms that
// hold exactly when Poisson's ratios vanish, and the rigid limit.
#include "verification/continuum_cases.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace verification;

TEST(SteelPlatens, BondedStackWithoutPoissonEffectIsASeriesOfBars) {
  // nu = 0 in specimen and platens: no lateral coupling, so the bonded stack is three bars in
  // series, exact for linear elements: E_app = H / (H / E + 2 t / E_p). By hand with E = 60 GPa,
  // E_p = 200 GPa, H = 32 mm, t = 10 mm: 32 / (32 / 60 + 20 / 200) = 32 / 0.63333 = 50.526 GPa.
  ContinuumSpecimen s;
  s.material = {60e9, 0.0};
  s.refinements = 0;
  const SteelPlatens steel{{200e9, 0.0}, 10e-3};
  const ApparentResponse r = steel_platen_compression(s, steel, PlatenInterface::bonded);
  EXPECT_NEAR(r.E, 32.0 / (32.0 / 60.0 + 20.0 / 200.0) * 1e9, 1e-9 * r.E);
  EXPECT_NEAR(r.nu_hull_mean, 0.0, 1e-9);
  const ApparentResponse f = steel_platen_compression(s, steel, PlatenInterface::frictionless_series);
  EXPECT_NEAR(f.E, r.E, 1e-9 * r.E);  // the same series of bars
}

TEST(SteelPlatens, StiffPlatensReproduceBondedRigidPlatens) {
  ContinuumSpecimen s;
  s.material = {70e9, 0.25};
  s.refinements = 1;
  const SteelPlatens rigid{{1e18, 0.3}, 10e-3};
  const ApparentResponse steel = steel_platen_compression(s, rigid, PlatenInterface::bonded);
  const ApparentResponse bonded = rigid_platen_compression(s, PlatenCondition::bonded);
  // The two meshes differ along z (4 mm coarse cells in the stack, 8 mm in the specimen alone), so
  // they agree to their discretisation error at one refinement: 0.34% on E, 0.0044 on nu measured.
  EXPECT_NEAR(steel.E / bonded.E, 1.0, 1e-2);
  EXPECT_NEAR(steel.nu_hull_mean, bonded.nu_hull_mean, 1e-2);
  // End restraint lowers the hull-mean nu below the material's.
  EXPECT_LT(bonded.nu_hull_mean, 0.25);
}

// Softening the platens from 200 to 100 GPa adds compliance in series with the specimen; as bars
// (uniaxial stress in the platens) it adds (2 t / H) (1 / E_p2 - 1 / E_p1) to 1 / E_app whatever the
// specimen does, so the specimen's part cancels. The bonded interface and the ram hold the platen
// faces laterally, which stiffens the platens a little against bars: the measured increment is
// PRINTED below and must lie within 5% of the bar value.
TEST(SteelPlatens, SofterPlatensAddTheirSeriesComplianceToTheApparentModulus) {
  ContinuumSpecimen s;
  s.material = {70e9, 0.25};
  s.refinements = 0;
  const double t = 10e-3, H = 32e-3;
  const ApparentResponse a = steel_platen_compression(s, {{200e9, 0.3}, t}, PlatenInterface::bonded);
  const ApparentResponse b = steel_platen_compression(s, {{100e9, 0.3}, t}, PlatenInterface::bonded);
  const double bars = 2.0 * t / H * (1.0 / 100e9 - 1.0 / 200e9);
  const double measured = 1.0 / b.E - 1.0 / a.E;
  std::printf("compliance increment %.6g 1/Pa, bars %.6g 1/Pa, ratio %.5f\n", measured, bars, measured / bars);
  EXPECT_NEAR(measured / bars, 1.0, 0.05);
}

TEST(RigidPlatens, BulgeProfileIsFlatWithoutFrictionAndPinnedAtBondedEnds) {
  ContinuumSpecimen s;
  s.material = {70e9, 0.25};
  s.refinements = 1;
  const ApparentResponse free = rigid_platen_compression(s, PlatenCondition::frictionless);
  ASSERT_GE(free.bulge.size(), 5u);
  for (const auto& [z, f] : free.bulge) EXPECT_NEAR(f, 0.25, 1e-9) << "z " << z;  // homogeneous: u_r / r = nu eps
  const ApparentResponse held = rigid_platen_compression(s, PlatenCondition::bonded);
  EXPECT_NEAR(held.bulge.front().second, 0.0, 1e-12);  // the bonded ends cannot move radially
  EXPECT_NEAR(held.bulge.back().second, 0.0, 1e-12);
  const double mid = held.bulge[held.bulge.size() / 2].second;
  EXPECT_GT(mid, held.nu_hull_mean);  // the barrel: largest at mid-height
}

TEST(SteelPlatens, FrictionlessContactWithStiffPlatensIsTheHomogeneousSolution) {
  // Platens that do not deform and transmit no shear: the specimen is in uniform uniaxial stress,
  // which Q1 elements represent exactly; E and nu come back, the bulge is flat.
  ContinuumSpecimen s;
  s.material = {70e9, 0.25};
  s.refinements = 1;
  const ApparentResponse r = steel_platen_compression(s, {{1e18, 0.3}, 10e-3}, PlatenInterface::frictionless);
  EXPECT_NEAR(r.E / 70e9, 1.0, 1e-6);
  s.refinements = 0;  // the coarse mesh has no vertex on the axis: the rigid modes are held in the mean
  const ApparentResponse coarse = steel_platen_compression(s, {{1e18, 0.3}, 10e-3}, PlatenInterface::frictionless);
  EXPECT_NEAR(coarse.E / 70e9, 1.0, 1e-6);
  EXPECT_NEAR(coarse.nu_hull_mean, 0.25, 1e-6);
  EXPECT_NEAR(r.nu, 0.25, 1e-6);
  for (const auto& [z, f] : r.bulge) EXPECT_NEAR(f, 0.25, 1e-6) << "z " << z;
  EXPECT_NEAR(r.interface_pressure_min / r.interface_pressure_mean, 1.0, 1e-6);  // uniform
}

TEST(SteelPlatens, FrictionlessContactWithoutPoissonEffectIsASeriesOfBars) {
  ContinuumSpecimen s;
  s.material = {60e9, 0.0};
  s.refinements = 1;
  const ApparentResponse r = steel_platen_compression(s, {{200e9, 0.0}, 10e-3}, PlatenInterface::frictionless);
  EXPECT_NEAR(r.E, 32.0 / (32.0 / 60.0 + 20.0 / 200.0) * 1e9, 1e-9 * r.E);  // as the bonded stack, by hand
}

TEST(SteelPlatens, FrictionlessContactLiesBelowBondedAndStaysInCompression) {
  ContinuumSpecimen s;
  s.material = {70e9, 0.25};
  s.refinements = 1;
  const SteelPlatens steel{{200e9, 0.3}, 10e-3};
  const ApparentResponse free = steel_platen_compression(s, steel, PlatenInterface::frictionless);
  const ApparentResponse bonded = steel_platen_compression(s, steel, PlatenInterface::bonded);
  const ApparentResponse series = steel_platen_compression(s, steel, PlatenInterface::frictionless_series);
  // Sliding ends restrain less than bonded ones, and the steel's compliance lowers E below the
  // rock's own.
  EXPECT_LT(free.E, bonded.E);
  EXPECT_LT(free.E, 70e9);
  // The tied interface is a contact only if it never pulls: the pressure stays positive.
  EXPECT_GT(free.interface_pressure_min, 0.0);
  // The series estimate (uniform stress in the specimen, uniform pressure on the platens) is the
  // same to the dishing of the platen face, which is slight: measured 2e-5 here (Q1, 1 refinement).
  EXPECT_NEAR(series.E / free.E, 1.0, 1e-3);
  EXPECT_GT(free.nu_hull_mean, bonded.nu_hull_mean);
}

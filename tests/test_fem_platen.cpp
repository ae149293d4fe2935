// Deformable steel platens (coupling/) on a small bonded specimen: the FE ram reaction balances the
// sphere forces, a very stiff platen reproduces the rigid one, a steel platen's compliance lowers
// the apparent modulus, refining the coupling interval changes little, triaxial tests run through
// them, and a stored Gmsh mesh gives the generated platen.
#include "coupling/fem_platen.hpp"
#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"
#include "dem/packing.hpp"
#include "small_specimen.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace dem;

namespace {

Parameters small_specimen() {
  Parameters p = test_support::small_specimen();
  p.test.max_strain = 1.2e-3;  // elastic stage
  p.platens.thickness = 6e-3;
  p.platens.refinements = 2;
  return p;
}

const Particles& packing() { return test_support::small_packing(); }

struct PlatenRun {
  TestResult result;
  std::vector<std::shared_ptr<coupling::FemPlatenHook>> hooks;
};

PlatenRun run_with(const Parameters& p) {
  PlatenRun r;
  auto sim = make_bonded_simulation(packing(), p);
  r.result = run_laboratory_test(*sim, p, nullptr, coupling::fem_platens(&r.hooks));
  return r;
}

}  // namespace

TEST(FemPlaten, RamReactionBalancesTheSphereForces) {
  Parameters p = small_specimen();
  p.platens.type = PlatenKind::fem;
  const PlatenRun r = run_with(p);
  ASSERT_EQ(r.hooks.size(), 2u);
  for (const auto& h : r.hooks) {
    const Eigen::Vector3d f = h->sphere_force_sum(), ram = h->ram_reaction();
    ASSERT_GT(std::abs(f.z()), 10.0);  // loaded
    EXPECT_LT((f + ram).norm() / f.norm(), 1e-6) << "spheres " << f.transpose() << ", ram " << ram.transpose();
    EXPECT_GT(h->compliance().n_face_dofs(), 100u);
  }
}

TEST(FemPlaten, VeryStiffPlatenReproducesTheRigidPlaten) {
  Parameters p = small_specimen();
  const PlatenRun rigid = run_with(p);
  p.platens.type = PlatenKind::fem;
  p.platens.E = 200e9 * 1e4;
  const PlatenRun stiff = run_with(p);
  EXPECT_NEAR(stiff.result.axial.macro.platen.E_average / rigid.result.axial.macro.platen.E_average, 1.0, 2e-3);
  EXPECT_NEAR(stiff.result.axial.macro.platen.nu_average, rigid.result.axial.macro.platen.nu_average, 2e-3);
  EXPECT_NEAR(stiff.result.axial.macro.peak_stress / rigid.result.axial.macro.peak_stress, 1.0, 5e-3);
}

TEST(FemPlaten, SteelPlatenComplianceLowersTheApparentModulusAndIntervalRefinementChangesLittle) {
  Parameters p = small_specimen();
  const PlatenRun rigid = run_with(p);
  p.platens.type = PlatenKind::fem;
  const PlatenRun steel = run_with(p);
  // Platen approach includes the platens' own compression: the apparent E drops (by about
  // 2 t E_specimen / (H E_steel) ~ 5% here) and stays within the same order.
  EXPECT_LT(steel.result.axial.macro.platen.E_average, 0.995 * rigid.result.axial.macro.platen.E_average);
  EXPECT_GT(steel.result.axial.macro.platen.E_average, 0.7 * rigid.result.axial.macro.platen.E_average);
  p.platens.update_interval = 5;
  const PlatenRun fine = run_with(p);
  std::printf("E rigid %.4g, steel %.4g, steel (interval 5) %.4g GPa; nu %.4f %.4f %.4f\n", rigid.result.axial.macro.platen.E_average * 1e-9,
              steel.result.axial.macro.platen.E_average * 1e-9, fine.result.axial.macro.platen.E_average * 1e-9, rigid.result.axial.macro.platen.nu_average,
              steel.result.axial.macro.platen.nu_average, fine.result.axial.macro.platen.nu_average);
  EXPECT_NEAR(fine.result.axial.macro.platen.E_average / steel.result.axial.macro.platen.E_average, 1.0, 0.02);  // measured 0.9%
  EXPECT_NEAR(fine.result.axial.macro.platen.nu_average, steel.result.axial.macro.platen.nu_average, 5e-3);
}

TEST(FemPlaten, DirectTensionThroughGluedSteelPlatens) {
  Parameters p = small_specimen();
  p.test.type = TestKind::tension;
  p.test.max_strain = 2e-3;
  p.platens.type = PlatenKind::fem;
  auto sim_hooks = run_with(p);
  EXPECT_GT(sim_hooks.result.axial.tensile_strength, 5e6);
  EXPECT_EQ(sim_hooks.result.stop_reason, "post_peak");
  for (const auto& h : sim_hooks.hooks) {
    const Eigen::Vector3d f = h->sphere_force_sum();
    if (f.norm() > 0.0) {
      EXPECT_LT((f + h->ram_reaction()).norm() / f.norm(), 1e-6);
    }
  }
}

TEST(FemPlaten, StoredGmshMeshGivesTheGeneratedPlaten) {
  // meshes/platen_d16_t10.msh was written by make_platen_mesh 8 10 from the generator's coarse
  // cylinder: read with GridIn, refined and placed, it must be the same platen to round-off.
  coupling::PlatenSpec generated;
  generated.radius = 8e-3;
  generated.thickness = 10e-3;
  generated.contact_z = 1e-3;
  generated.below_specimen = false;
  generated.refinements = 1;
  coupling::PlatenSpec stored = generated;
  stored.radius = 1.0;  // replaced by the file's
  stored.mesh_file = ROCKDEM_SOURCE_DIR "/meshes/platen_d16_t10.msh";
  const coupling::PlatenCompliance a(generated), b(stored);
  EXPECT_EQ(a.n_dofs(), b.n_dofs());
  EXPECT_EQ(a.n_face_dofs(), b.n_face_dofs());
  EXPECT_NEAR(b.spec().radius, 8e-3, 1e-12);
  EXPECT_NEAR(b.spec().thickness, 10e-3, 1e-12);
  EXPECT_NEAR(b.max_point_compliance() / a.max_point_compliance(), 1.0, 1e-9);
  const std::vector<coupling::PlatenCompliance::Stencil> at = {a.locate(1e-3, 2e-3)}, bt = {b.locate(1e-3, 2e-3)};
  std::vector<Eigen::Vector3d> ua, ub;
  a.displacements(at, {Eigen::Vector3d(0, 0, 10.0)}, at, ua);
  b.displacements(bt, {Eigen::Vector3d(0, 0, 10.0)}, bt, ub);
  EXPECT_NEAR(ub[0].z() / ua[0].z(), 1.0, 1e-9);

  coupling::PlatenSpec missing = generated;
  missing.mesh_file = "/nonexistent/platen.msh";
  EXPECT_THROW(coupling::PlatenCompliance{missing}, std::runtime_error);
}

TEST(FemPlaten, TriaxialTestThroughSteelPlatens) {
  // Confinement by the membrane with both FEM platens servo-controlled to p, then axial loading:
  // the confinement balances (both platens carry p within 1%), the rams balance the spheres at the
  // end, and the steel's compliance lowers the apparent modulus against rigid platens at the same p.
  Parameters p = small_specimen();
  p.test.type = TestKind::triaxial;
  p.test.confining_pressure = 5e6;
  p.test.max_strain = 8e-4;
  const PlatenRun rigid = run_with(p);
  p.platens.type = PlatenKind::fem;
  const PlatenRun steel = run_with(p);
  EXPECT_EQ(steel.result.stop_reason, "max_strain");
  EXPECT_EQ(steel.result.confining_pressure, 5e6);
  ASSERT_EQ(steel.hooks.size(), 2u);
  for (const auto& h : steel.hooks) {
    const Eigen::Vector3d f = h->sphere_force_sum();
    ASSERT_GT(std::abs(f.z()), 10.0);
    EXPECT_LT((f + h->ram_reaction()).norm() / f.norm(), 1e-6);
  }
  EXPECT_LT(steel.result.axial.macro.platen.E_average, 0.995 * rigid.result.axial.macro.platen.E_average);
  EXPECT_GT(steel.result.axial.macro.platen.E_average, 0.7 * rigid.result.axial.macro.platen.E_average);
}

// Case 5: the confined elastic response, hydrostatic pressure on the lateral boundary and both
// platens (Sec. 3.1), from p / 2 to p (the increment leaves the seating of the rough surfaces out).
//   The interior (particle best fit of the central sub-volume) must compress by dp / K with
//   K = E / (3 (1 - 2 nu)) from the interior E and nu of the uniaxial probe (the same strain
//   measure), within their packing scatter propagated to K;
//   the paper's membrane (Eq. 6) and a rigid servo-controlled lateral wall must give the same
//   interior strain; the specimen's K (platens and boundary spheres) must lie below the Voigt bound
//   for a hydrostatic load.
// Reported beside them: the boundary-measured volumetric strains against dp / K of the platen-
// measured E and nu. They differ: under the membrane every boundary sphere is pushed on its own
// into the rough surface layer, which a rigid wall bridges, so the boundary layer is softer.
#include "suite.hpp"

#include "verification/micromechanics.hpp"

#include <cmath>
#include <iostream>

namespace verify {

void confined_cases(Suite& suite, Context& ctx) {
  const Specimen& sp = ctx.specimens.front();
  const double p = 10e6, dp = 0.5 * p;
  const verification::StrainMeasure& interior = sp.frictionless.particle_fit;
  const verification::StrainMeasure& apparent = sp.frictionless.platen;
  const double K_int = interior.E / (3.0 * (1.0 - 2.0 * interior.nu));
  const double K_app = apparent.E / (3.0 * (1.0 - 2.0 * apparent.nu));
  const double tol_E = ctx.tolerance_E(), tol_nu = ctx.tolerance_nu();
  const double tol_K = tol_E + 2.0 * tol_nu / (1.0 - 2.0 * interior.nu);  // dK/K = dE/E + 2 dnu / (1 - 2 nu)
  auto t0 = std::chrono::steady_clock::now();
  dem::Parameters q = ctx.p;
  q.test.lateral_boundary = dem::LateralBoundaryKind::membrane;
  const verification::ConfinedResult m = verification::confined_compression(sp.packing, q, p, ctx.deformable_platens);
  const double t_m = since(t0);
  std::cerr << "  membrane, 5 -> 10 MPa: volumetric strain " << m.volumetric_strain << " (interior fit "
            << m.volumetric_strain_fit << "), K " << m.bulk_modulus * 1e-9 << " GPa, " << m.steps << " steps"
            << (m.balanced ? "" : ", NOT balanced") << std::endl;
  suite.add({"confined_membrane_interior_volumetric_strain", "interior volumetric strain, p = 5 -> 10 MPa, membrane + platens",
             dp / K_int, "dp / K, K from the interior E and nu of the uniaxial probe (scatter propagated to K)",
             m.volumetric_strain_fit, tol_K}, t_m);
  t0 = std::chrono::steady_clock::now();
  q.test.lateral_boundary = dem::LateralBoundaryKind::servo_wall;
  const verification::ConfinedResult w = verification::confined_compression(sp.packing, q, p, ctx.deformable_platens);
  std::cerr << "  servo wall, 5 -> 10 MPa: volumetric strain " << w.volumetric_strain << " (interior fit "
            << w.volumetric_strain_fit << "), K " << w.bulk_modulus * 1e-9 << " GPa, " << w.steps << " steps"
            << (w.balanced ? "" : ", NOT balanced") << std::endl;
  suite.add({"confined_membrane_vs_rigid_wall_interior", "interior volumetric strain under the membrane",
             w.volumetric_strain_fit, "same specimen in a rigid frictionless wall servo-controlled to p (tolerance 2%)",
             m.volumetric_strain_fit, 0.02}, since(t0));
  const verification::BondFabric& f = sp.fabric;
  const verification::IsotropicEstimate v = verification::voigt_estimate(f.normals, f.lengths, f.kn, f.ks, f.volume);
  suite.add({"confined_K_below_voigt", "K (Pa) of the specimen under the membrane (platens + boundary spheres)", v.K_hydrostatic,
             "Voigt estimate of the bonds under hydrostatic stress: an upper bound", m.bulk_modulus, 0.0, Judge::upper_bound});
  suite.add({"confined_membrane_boundary_volumetric_strain", "volumetric strain from the platens and boundary spheres, membrane",
             dp / K_app, "dp / K of the platen-measured E, nu (reported: the membrane's boundary layer is softer)",
             m.volumetric_strain, 0.0, Judge::info});
  suite.add({"confined_rigid_wall_boundary_volumetric_strain", "volumetric strain from the platens and boundary spheres, rigid wall",
             dp / K_app, "dp / K of the platen-measured E, nu (reported)", w.volumetric_strain, 0.0, Judge::info});
  ctx.data["confined"] = {{"pressure_MPa", {dp * 1e-6, p * 1e-6}},
                          {"K_interior_from_uniaxial_GPa", K_int * 1e-9},
                          {"K_apparent_from_uniaxial_GPa", K_app * 1e-9},
                          {"membrane", {{"K_GPa", m.bulk_modulus * 1e-9}, {"volumetric_strain", m.volumetric_strain},
                                        {"volumetric_strain_interior", m.volumetric_strain_fit}, {"balanced", m.balanced}}},
                          {"servo_wall", {{"K_GPa", w.bulk_modulus * 1e-9}, {"volumetric_strain", w.volumetric_strain},
                                          {"volumetric_strain_interior", w.volumetric_strain_fit}, {"balanced", w.balanced}}},
                          {"voigt_K_hydrostatic_GPa", v.K_hydrostatic * 1e-9}};
}

}  // namespace verify

// The elastic measurements of the verification suite on a bonded DEM specimen.
//
// elastic_compression: the platens close at the input strain rate, through the laboratory protocol
// with the input's platens (rigid frictionless, Coulomb, glued, or FEM), to half of a small axial
// strain (test.probe_strain, else test.max_strain, default 6e-4: elastic_probe_parameters) and hold
// still until the assembly is in equilibrium (state A: mean unbalanced / mean contact force below
// `equilibrium_ratio`, the two platen forces within 0.1%); then close as much again and hold
// (state B). The moduli are incremental from A to B: the first half seats the rough specimen ends
// on the platens (at first only the lowest sphere touches a platen), which a secant from zero would
// count as specimen compliance, and equilibrium leaves no inertia in them.
// The stress is the mean platen stress; the strain is measured three ways (issue 5, case 2):
//   platen:       platen approach over the height; lateral from the boundary spheres' radial motion
//                 (each over its own radial position);
//   gauge:        the laboratory's internal gauge (dem::AxialGauge over the central half of the
//                 height; lateral from the boundary spheres between its two planes);
//   particle fit: best-fit strain of the sphere displacements in the central sub-volume
//                 (|z - z_mid| < H/4, r < 0.6 R), away from the platens and the free surface;
//   contact fit:  best-fit strain of the relative displacements of the bonds inside that sub-volume.
// Each gives E = (sigma_B - sigma_A) / eps_axial and nu = eps_lateral / eps_axial, strains from A to B.
//
// confined_compression: the hydrostatic test (membrane or servo wall, test.lateral_boundary) to
// p / 2 and to p; the volumetric strain increment between them (platens and boundary spheres, and
// the particle fit) gives K = (p / 2) / d(eps_v).
// Both probes lift the bond strengths out of reach (Sec. 4.1: deformability is identified "under
// non-failure condition").
#pragma once

#include "dem/parameters.hpp"
#include "dem/platens.hpp"
#include "dem/particles.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace verification {

struct StrainMeasure {
  double axial = 0.0;    // compression positive
  double lateral = 0.0;  // expansion positive (mean of xx and yy)
  double E = 0.0;        // Pa
  double nu = 0.0;
};

struct ElasticProbeResult {
  double axial_stress = 0.0;  // Pa, compression positive, mean of the platens at equilibrium B
  StrainMeasure platen, particle_fit, contact_fit;
  StrainMeasure gauge;  // internal axial gauge over the central half, boundary spheres between its planes
  std::size_t n_fit_particles = 0, n_fit_contacts = 0;
  double unbalanced_force_ratio = 0.0;  // at the end of the hold
  std::int64_t loading_steps = 0, hold_steps = 0;
  std::int64_t bonds_broken = 0;
  double wall_s = 0.0;
  std::vector<double> curve_strain, curve_stress;  // loading branch (platen strain, Pa)
};

// The input as elastic_compression runs it: bond strengths lifted out of reach, no VTK frames,
// test.max_strain at test.probe_strain where that is given, else at 6e-4 where the input's is at or
// past 5e-3 (the laboratory default, 0.01, is far past the elastic range). 6e-4 suits the default
// specimen, whose platen tangent modulus reaches 91% of its linear value by 3e-4, where state A
// sits; a specimen with coarser ends seats longer: on the 300-sphere quick specimen the platen
// stress is still 0.05 MPa at 3e-4 and the tangent reaches 95% of its linear value only near 3e-3
// (quick_specimen_overrides set test.probe_strain for it), test.strain_rate_per_s at least 10 (both states are held to
// equilibrium, so the rate only sets how long it takes: 10/s changed E by 0.2% and nu by 0.002
// against 2.5/s on the default specimen). Reports write these values beside the input.
dem::Parameters elastic_probe_parameters(dem::Parameters p);

ElasticProbeResult elastic_compression(const dem::Particles& packing, dem::Parameters p,
                                       const dem::DeformablePlatenFactory& deformable = {},
                                       double equilibrium_ratio = 1e-4, std::int64_t max_hold_steps = 200000);

struct ConfinedResult {
  double pressure = 0.0;               // Pa
  double volumetric_strain = 0.0;      // from p / 2 to p: platens + boundary spheres, compression positive
  double volumetric_strain_fit = 0.0;  // from p / 2 to p: trace of the particle best fit (central sub-volume)
  double bulk_modulus = 0.0;           // Pa, (p / 2) / volumetric_strain
  std::int64_t steps = 0;
  double wall_s = 0.0;
  bool balanced = false;
};

ConfinedResult confined_compression(const dem::Particles& packing, dem::Parameters p, double pressure,
                                    const dem::DeformablePlatenFactory& deformable = {});

// The bonds of the packing as bonded at the start of a test: unit normals, branch lengths (m),
// springs (N/m) and the specimen volume (m^3), for the micromechanical estimates.
struct BondFabric {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> lengths, kn, ks;
  double volume = 0.0;
};
BondFabric bond_fabric(const dem::Particles& packing, const dem::Parameters& p);

}  // namespace verification

// Continuum references of the 16 x 32 mm specimen, solved with fem::ElasticBody (deal.II), with the
// boundary families of the DEM tests. Each returns the apparent quantities a DEM test measures.
//   frictionless rigid platens: bottom u_z = 0, top u_z = -delta, lateral surface free; rigid modes
//     removed at two bottom vertices. Homogeneous uniaxial stress: apparent E = E, nu = nu exactly.
//   bonded rigid platens: both platen faces fully held (u = 0 / u = (0, 0, -delta)): end restraint,
//     apparent E above E.
//   lateral pressure p on the hull and both ends (hydrostatic): uniform compression, volumetric
//     strain p / K (Lame).
#pragma once

#include "fem/elastic_body.hpp"

namespace verification {

struct ContinuumSpecimen {
  double radius = 8e-3, height = 32e-3;  // m
  fem::ElasticMaterial material{70e9, 0.25};
  unsigned degree = 1, refinements = 1;
};

struct ApparentResponse {
  double E = 0.0;             // Pa: platen stress / platen strain
  double nu = 0.0;            // mid-height radial displacement / radius over axial strain
  double volumetric_strain = 0.0;
  std::size_t n_dofs = 0;
};

enum class PlatenCondition { frictionless, bonded };
ApparentResponse rigid_platen_compression(const ContinuumSpecimen& s, PlatenCondition c, double axial_strain = 1e-4);
ApparentResponse hydrostatic_compression(const ContinuumSpecimen& s, double pressure);

}  // namespace verification

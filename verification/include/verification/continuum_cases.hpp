// Continuum references of the 16 x 32 mm specimen, solved with fem::ElasticBody (deal.II), with the
// boundary families of the DEM tests. Each returns the apparent quantities a DEM test measures.
//   frictionless rigid platens: bottom u_z = 0, top u_z = -delta, lateral surface free; rigid modes
//     removed at two bottom vertices. Homogeneous uniaxial stress: apparent E = E, nu = nu exactly.
//   bonded rigid platens: both platen faces fully held (u = 0 / u = (0, 0, -delta)): end restraint,
//     apparent E above E.
//   lateral pressure p on the hull and both ends (hydrostatic): uniform compression, volumetric
//     strain p / K (Lame).
//   steel platens (bonded): the specimen between two elastic platens of its diameter, three
//     bodies of one mesh (fem::make_cylinder_stack) with the touching faces tied in all three
//     displacement components; platen back faces bonded to the rams (held / moved by delta);
//     apparent strain = ram approach over the specimen height, as the DEM's FEM-platen test
//     measures it.
//   steel platens (frictionless): the same stack, the specimen's end faces tied to the platens'
//     in the axial displacement only (no shear
//     transmitted, no opening: the solution checks that the interface pressure stays compressive,
//     which makes it the frictionless contact solution); the specimen's in-plane rigid modes held in
//     the mean over its bottom face.
//   steel platens (frictionless, series estimate): the specimen in uniform uniaxial stress sigma,
//     each platen (back face held) under the uniform pressure sigma on its contact face; apparent
//     strain = sigma / E + 2 w / H with w the area-mean face displacement. Approximate (the
//     dished platen face makes the real pressure non-uniform); within 2e-5 of the contact solution
//     for 200 GPa steel on a 70 GPa rock.
// nu_hull_mean is the mean radial strain of the hull vertices over the specimen's height over the
// axial strain (what the DEM's boundary spheres measure); nu, for frictionless platens, is the
// mid-height value (steel frictionless: the mid-height vertex ring's).
#pragma once

#include "fem/elastic_body.hpp"

#include <utility>
#include <vector>

namespace verification {

struct ContinuumSpecimen {
  double radius = 8e-3, height = 32e-3;  // m
  fem::ElasticMaterial material{70e9, 0.25};
  unsigned degree = 1, refinements = 1;
};

struct ApparentResponse {
  double E = 0.0;             // Pa: platen stress / platen strain
  double nu = 0.0;            // mid-height radial displacement / radius over axial strain
  double nu_hull_mean = 0.0;
  // Radial bulge profile: (z, u_r / r / axial strain) at each ring of hull vertices in the specimen.
  std::vector<std::pair<double, double>> bulge;
  double volumetric_strain = 0.0;
  // Steel frictionless: the specimen's end-face pressure (Pa, compression positive) at the face
  // quadrature points: its least value (must stay > 0 for the tied interface to be a contact) and
  // its mean (the ram force over the face area).
  double interface_pressure_min = 0.0, interface_pressure_mean = 0.0;
  std::size_t n_dofs = 0;
};

enum class PlatenCondition { frictionless, bonded };
ApparentResponse rigid_platen_compression(const ContinuumSpecimen& s, PlatenCondition c, double axial_strain = 1e-4);
struct SteelPlatens {
  fem::ElasticMaterial material{200e9, 0.3};
  double thickness = 10e-3;  // m
};
enum class PlatenInterface { bonded, frictionless, frictionless_series };
ApparentResponse steel_platen_compression(const ContinuumSpecimen& s, const SteelPlatens& platens, PlatenInterface c,
                                          double axial_strain = 1e-4);
ApparentResponse hydrostatic_compression(const ContinuumSpecimen& s, double pressure);

}  // namespace verification

// Linear elasticity of a solid cylinder under axisymmetric loading, in the (r, z) half-plane: an
// independent check of the 3D reference solutions (fem::ElasticBody) of the specimen between rigid
// platens, with far finer meshes than 3D allows at the platen edges.
//
// Problem: the cylinder 0 <= r <= R, 0 <= z <= H, isotropic (E, nu), u = (u_r(r, z), u_z(r, z)), no
// body force, hull free. The bottom platen face z = 0 holds u_z = 0, the top z = H is pressed by
// u_z = -delta; bonded platens also hold u_r = 0 on both faces (the end restraint that stiffens the
// specimen, with a stress singularity at the edge r = R), frictionless ones leave u_r free (then the
// solution is the homogeneous uniaxial stress, exact for Q1). On the axis u_r = 0.
//
// Weak form (the factor 2 pi r of the volume element kept): find u with
//   a(u, v) = int eps(v) . C eps(u) 2 pi r dr dz = 0 for all admissible v,
// with the strain vector eps = (du_r/dr, du_z/dz, u_r / r, du_r/dz + du_z/dr) (engineering shear)
// and C the isotropic stiffness (lambda + 2 mu on the diagonal of the three normal strains, lambda
// between them, mu for the shear). The hoop strain u_r / r is evaluated at the Gauss points, all of
// which lie off the axis.
//
// The platen force is taken from the strain energy, F = 2 U / delta with U = a(u, u) / 2 (the work
// of the platen on the specimen), which converges at twice the rate of the displacements and needs no
// reaction post-processing. Apparent modulus: E_app = (F / pi R^2) / (delta / H).
//
// Mesh: 1 x 2 square cells refined `global_refinements` times, then the cells touching the two platen
// edges (r = R, z = 0 and z = H) refined `edge_refinements` more times (hanging nodes constrained), so
// the singularity is resolved by a graded mesh. Solved with UMFPACK. Layout of deal.II's step-8:
// setup_system, assemble_system, solve, then the measured quantity.
#pragma once

#include <cstddef>

namespace fem {

struct AxisymmetricCylinderResult {
  double apparent_modulus = 0.0;  // Pa
  double strain_energy = 0.0;     // J
  std::size_t n_dofs = 0, n_cells = 0;
};

struct AxisymmetricCylinderProblem {
  double radius = 8e-3, height = 32e-3;  // m
  double E = 70e9, nu = 0.25;            // Pa, -
  bool bonded_ends = true;               // false: frictionless platens
  unsigned degree = 1;
  unsigned global_refinements = 4, edge_refinements = 0;
  double axial_strain = 1e-4;            // delta / H
};

AxisymmetricCylinderResult solve_axisymmetric_cylinder(const AxisymmetricCylinderProblem& problem);

}  // namespace fem

// Meshes of circular cylinders along z (platens, and the 16 x 32 mm specimen of the continuum
// references), made with deal.II's GridGenerator::subdivided_cylinder and turned from its x axis to
// z. Boundary ids: 0 the hull (with a cylindrical manifold, so refinement follows the circle),
// 1 the face at z = z_bottom, 2 the face at z = z_top.
#pragma once

#include <deal.II/grid/tria.h>

namespace fem {

enum CylinderBoundary : unsigned { hull = 0, bottom_face = 1, top_face = 2 };

struct CylinderMeshSpec {
  double radius = 8e-3;      // m
  double z_bottom = 0.0;     // m
  double z_top = 10e-3;      // m
  unsigned axial_cells = 1;  // coarse cells along the axis (before refinement)
  unsigned refinements = 1;  // global refinements
};

void make_cylinder_mesh(dealii::Triangulation<3>& mesh, const CylinderMeshSpec& spec);

}  // namespace fem

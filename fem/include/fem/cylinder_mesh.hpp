// Meshes of circular cylinders along z (platens, and the 16 x 32 mm specimen of the continuum
// references), made with deal.II's GridGenerator::subdivided_cylinder and turned from its x axis to
// z. Boundary ids: 0 the hull (with a cylindrical manifold, so refinement follows the circle),
// 1 the face at z = z_bottom, 2 the face at z = z_top.
#pragma once

#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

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

// Coaxial cylinders of one radius stacked along z (a specimen between two platens), each part its
// own body: the parts share no vertices, so a face where two meet is boundary of both and the
// caller couples them with constraints (ElasticBody::tie_component: a frictionless interface).
// Part k (in the order given, each with its own axial_cells; the radii must agree) gets
// material_id k, boundary id 2k + 1 on its lowest face and 2k + 2 on its highest, and the hull id
// 0 with the cylindrical manifold; the stack is refined `refinements` times (the parts'
// own refinements are ignored).
void make_cylinder_stack(dealii::Triangulation<3>& mesh, const std::vector<CylinderMeshSpec>& parts, unsigned refinements);
inline dealii::types::boundary_id stack_bottom_face(unsigned part) { return static_cast<dealii::types::boundary_id>(2 * part + 1); }
inline dealii::types::boundary_id stack_top_face(unsigned part) { return static_cast<dealii::types::boundary_id>(2 * part + 2); }

// Coarse cylinders as Gmsh files (meshes/): write_cylinder_msh saves a mesh (refinements 0 is what
// one stores) with its face boundary ids as physical tags (the hull, id 0, is what is left
// untagged); read_cylinder_msh reads one with deal.II's GridIn, checks that it is a cylinder along
// z with faces 1 (lowest z) and 2 (highest z), attaches the hull's CylindricalManifold, refines it
// `refinements` times, and returns its radius and z range through `spec`.
void write_cylinder_msh(const dealii::Triangulation<3>& mesh, const std::string& file);
void read_cylinder_msh(dealii::Triangulation<3>& mesh, const std::string& file, unsigned refinements,
                       CylinderMeshSpec& spec);

}  // namespace fem

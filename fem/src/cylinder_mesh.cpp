#include "fem/cylinder_mesh.hpp"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <stdexcept>

namespace fem {

void make_cylinder_mesh(dealii::Triangulation<3>& mesh, const CylinderMeshSpec& s) {
  if (!(s.radius > 0.0) || !(s.z_top > s.z_bottom) || s.axial_cells == 0)
    throw std::invalid_argument("fem: a cylinder needs radius > 0, z_top > z_bottom and at least one axial cell");
  const double half = 0.5 * (s.z_top - s.z_bottom);
  dealii::GridGenerator::subdivided_cylinder(mesh, s.axial_cells, s.radius, half);
  // (x, y, z) -> (y, z, x): a cyclic permutation, so cells keep their orientation.
  const double z_mid = 0.5 * (s.z_top + s.z_bottom);
  dealii::GridTools::transform([z_mid](const dealii::Point<3>& p) { return dealii::Point<3>(p[1], p[2], p[0] + z_mid); },
                               mesh);
  mesh.reset_all_manifolds();
  mesh.set_manifold(0, dealii::CylindricalManifold<3>(dealii::Tensor<1, 3>({0.0, 0.0, 1.0}), dealii::Point<3>()));
  mesh.refine_global(s.refinements);
}

}  // namespace fem

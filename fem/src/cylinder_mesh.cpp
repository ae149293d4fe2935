#include "fem/cylinder_mesh.hpp"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <cmath>
#include <fstream>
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

void make_cylinder_stack(dealii::Triangulation<3>& mesh, const std::vector<CylinderMeshSpec>& parts, unsigned refinements) {
  if (parts.empty()) throw std::invalid_argument("fem: a cylinder stack needs at least one part");
  std::vector<dealii::Triangulation<3>> coarse(parts.size());
  std::vector<const dealii::Triangulation<3>*> pointers;
  unsigned n_vertices = 0;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (std::abs(parts[k].radius - parts[0].radius) > 1e-12 * parts[0].radius)
      throw std::invalid_argument("fem: the parts of a cylinder stack must have one radius");
    CylinderMeshSpec s = parts[k];
    s.refinements = 0;
    make_cylinder_mesh(coarse[k], s);
    for (const auto& cell : coarse[k].active_cell_iterators()) cell->set_material_id(static_cast<dealii::types::material_id>(k));
    n_vertices += coarse[k].n_used_vertices();
    pointers.push_back(&coarse[k]);
  }
  // A negative tolerance: no two vertices are "duplicates", so touching parts stay separate bodies.
  mesh.clear();
  dealii::GridGenerator::merge_triangulations(pointers, mesh, -1.0, true);
  if (mesh.n_used_vertices() != n_vertices)
    throw std::logic_error("fem: merging the cylinder stack joined parts at their shared faces");
  const double R = parts[0].radius;
  for (const auto& cell : mesh.active_cell_iterators()) {
    const CylinderMeshSpec& s = parts[cell->material_id()];
    const double tol = 1e-9 * (s.z_top - s.z_bottom);
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      const double z = face->center()[2];
      if (std::abs(z - s.z_bottom) < tol) {
        face->set_boundary_id(stack_bottom_face(cell->material_id()));
        face->set_manifold_id(dealii::numbers::flat_manifold_id);
      } else if (std::abs(z - s.z_top) < tol) {
        face->set_boundary_id(stack_top_face(cell->material_id()));
        face->set_manifold_id(dealii::numbers::flat_manifold_id);
      } else {
        for (unsigned v = 0; v < face->n_vertices(); ++v)
          if (std::abs(std::hypot(face->vertex(v)[0], face->vertex(v)[1]) - R) > 1e-9 * R)
            throw std::logic_error("fem: a cylinder stack face is neither an end nor on the hull");
        face->set_boundary_id(hull);
        face->set_all_manifold_ids(0);
      }
    }
  }
  mesh.set_manifold(0, dealii::CylindricalManifold<3>(dealii::Tensor<1, 3>({0.0, 0.0, 1.0}), dealii::Point<3>()));
  mesh.refine_global(refinements);
}

void write_cylinder_msh(const dealii::Triangulation<3>& mesh, const std::string& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("fem: cannot write mesh file " + file);
  dealii::GridOut g;
  g.set_flags(dealii::GridOutFlags::Msh(true, false));  // faces with their boundary ids
  out.precision(17);  // the stored mesh must reproduce the generated one to round-off
  g.write_msh(mesh, out);
}

void read_cylinder_msh(dealii::Triangulation<3>& mesh, const std::string& file, unsigned refinements,
                       CylinderMeshSpec& spec) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("fem: mesh file '" + file + "' cannot be opened");
  mesh.clear();
  dealii::GridIn<3> g;
  g.attach_triangulation(mesh);
  g.read_msh(in);
  double r = 0.0, z0 = 1e300, z1 = -1e300;
  for (const auto& v : mesh.get_vertices()) {
    r = std::max(r, std::hypot(v[0], v[1]));
    z0 = std::min(z0, v[2]);
    z1 = std::max(z1, v[2]);
  }
  bool has_bottom = false, has_top = false;
  for (const auto& cell : mesh.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      const double z = face->center()[2];
      const auto id = face->boundary_id();
      if (id == bottom_face) has_bottom = has_bottom || std::abs(z - z0) < 1e-9 * (z1 - z0);
      if (id == top_face) has_top = has_top || std::abs(z - z1) < 1e-9 * (z1 - z0);
      if (id == hull) {
        for (unsigned v = 0; v < face->n_vertices(); ++v)
          if (std::abs(std::hypot(face->vertex(v)[0], face->vertex(v)[1]) - r) > 1e-6 * r)
            throw std::runtime_error("fem: mesh file '" + file + "': an untagged (hull) face has a vertex off the cylinder's side");
        face->set_all_manifold_ids(0);
      }
    }
  if (!has_bottom || !has_top)
    throw std::runtime_error("fem: mesh file '" + file + "' needs physical tags 1 (face at the lowest z) and 2 (highest z)");
  mesh.set_manifold(0, dealii::CylindricalManifold<3>(dealii::Tensor<1, 3>({0.0, 0.0, 1.0}), dealii::Point<3>()));
  mesh.refine_global(refinements);
  spec.radius = r;
  spec.z_bottom = z0;
  spec.z_top = z1;
  spec.refinements = refinements;
}

}  // namespace fem

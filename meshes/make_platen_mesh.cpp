// Writes the coarse cylinder of fem::make_cylinder_mesh as a Gmsh .msh file (what meshes/ holds):
//   make_platen_mesh RADIUS_MM THICKNESS_MM OUT.msh
// z runs from 0 (physical tag 1, the back face of a bottom platen) to the thickness (tag 2); the
// hull is untagged (boundary 0). Read back with fem::read_cylinder_msh (platens.mesh_file).
#include "fem/cylinder_mesh.hpp"

#include <cmath>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: make_platen_mesh RADIUS_MM THICKNESS_MM OUT.msh\n";
    return 2;
  }
  try {
    fem::CylinderMeshSpec s;
    s.radius = std::stod(argv[1]) * 1e-3;
    s.z_bottom = 0.0;
    s.z_top = std::stod(argv[2]) * 1e-3;
    if (!(s.radius > 0.0) || !(s.z_top > 0.0)) throw std::invalid_argument("radius and thickness must be positive");
    s.axial_cells = std::max(1u, static_cast<unsigned>(std::lround(s.z_top / s.radius)));
    s.refinements = 0;
    dealii::Triangulation<3> mesh;
    fem::make_cylinder_mesh(mesh, s);
    fem::write_cylinder_msh(mesh, argv[3]);
    std::cout << "wrote " << argv[3] << ": " << mesh.n_active_cells() << " cells, " << mesh.n_vertices() << " vertices\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "make_platen_mesh: " << e.what() << "\n";
    return 1;
  }
}

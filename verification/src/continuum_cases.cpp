#include "verification/continuum_cases.hpp"

#include "fem/cylinder_mesh.hpp"

#include <cmath>

namespace verification {

namespace {
fem::CylinderMeshSpec mesh_spec(const ContinuumSpecimen& s) {
  fem::CylinderMeshSpec m;
  m.radius = s.radius;
  m.z_bottom = 0.0;
  m.z_top = s.height;
  m.axial_cells = static_cast<unsigned>(std::lround(s.height / s.radius));
  m.refinements = s.refinements;
  return m;
}
}  // namespace

ApparentResponse rigid_platen_compression(const ContinuumSpecimen& s, PlatenCondition c, double axial_strain) {
  dealii::Triangulation<3> mesh;
  fem::make_cylinder_mesh(mesh, mesh_spec(s));
  fem::ElasticBody body(mesh, s.degree, s.material);
  const double delta = axial_strain * s.height;
  const dealii::ComponentMask all(3, true);
  dealii::ComponentMask z_only(3, false);
  z_only.set(2, true);
  const auto top = [delta](const fem::Point&) { return fem::Vector3({0.0, 0.0, -delta}); };
  const auto zero = [](const fem::Point&) { return fem::Vector3(); };
  if (c == PlatenCondition::frictionless) {
    body.add_displacement(fem::bottom_face, zero, z_only);
    body.add_displacement(fem::top_face, top, z_only);
    body.add_vertex_constraint(fem::Point(0, 0, 0), 0, 0.0);
    body.add_vertex_constraint(fem::Point(0, 0, 0), 1, 0.0);
    body.add_vertex_constraint(fem::Point(s.radius, 0, 0), 1, 0.0);
  } else {
    body.add_displacement(fem::bottom_face, zero, all);
    body.add_displacement(fem::top_face, top, all);
  }
  body.setup_system();
  body.assemble_system();
  body.solve();
  ApparentResponse r;
  r.n_dofs = body.n_dofs();
  const double force = -body.reaction(fem::top_face)[2];  // the platen pushes down: reaction -z
  r.E = force / body.boundary_area(fem::top_face) / axial_strain;  // the discrete face's area
  if (c == PlatenCondition::frictionless) {
    const fem::Vector3 side = body.displacement_at(fem::Point(s.radius, 0, 0.5 * s.height));
    r.nu = side[0] / s.radius / axial_strain;
  }
  return r;
}

ApparentResponse hydrostatic_compression(const ContinuumSpecimen& s, double p) {
  dealii::Triangulation<3> mesh;
  fem::make_cylinder_mesh(mesh, mesh_spec(s));
  fem::ElasticBody body(mesh, s.degree, s.material);
  // Pressure on every surface (along the discrete normals); the rigid-body modes removed at the centre of the bottom face and
  // on its rim (the exact solution is x -> -(p / 3K) x about the origin, which these points obey).
  const double R = s.radius, H = s.height;
  body.add_pressure(fem::hull, p);
  body.add_pressure(fem::top_face, p);
  body.add_pressure(fem::bottom_face, p);
  body.add_vertex_constraint(fem::Point(0, 0, 0), 0, 0.0);
  body.add_vertex_constraint(fem::Point(0, 0, 0), 1, 0.0);
  body.add_vertex_constraint(fem::Point(0, 0, 0), 2, 0.0);
  body.add_vertex_constraint(fem::Point(R, 0, 0), 1, 0.0);
  body.add_vertex_constraint(fem::Point(R, 0, 0), 2, 0.0);
  body.add_vertex_constraint(fem::Point(0, R, 0), 2, 0.0);
  body.setup_system();
  body.assemble_system();
  body.solve();
  ApparentResponse r;
  r.n_dofs = body.n_dofs();
  const double ez = -body.displacement_at(fem::Point(0, 0, H))[2] / H;
  const double er = -body.displacement_at(fem::Point(R, 0, 0.5 * H))[0] / R;
  r.volumetric_strain = ez + 2.0 * er;
  return r;
}

}  // namespace verification

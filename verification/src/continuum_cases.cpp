#include "verification/continuum_cases.hpp"

#include "fem/cylinder_mesh.hpp"

#include <cmath>
#include <numeric>
#include <map>
#include <set>
#include <stdexcept>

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

// Mean radial strain u_r / r of the hull over z in [z0, z1] over the axial strain: vertex values
// averaged around each ring of vertices, then integrated along z with the trapezoid rule (a line
// integral over the piecewise linear profile); `profile` gets the ring values, also over the axial
// strain.
double hull_mean_radial(const fem::ElasticBody& body, double z0, double z1, double axial_strain,
                        std::vector<std::pair<double, double>>* profile = nullptr,
                        dealii::types::material_id material = dealii::numbers::invalid_material_id) {
  std::set<unsigned> seen;
  std::map<long, std::pair<double, int>> rings;  // z in nm -> (sum, count)
  for (const auto& cell : body.dof_handler().active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (material != dealii::numbers::invalid_material_id && cell->material_id() != material) continue;
      if (!face->at_boundary() || face->boundary_id() != fem::hull) continue;
      for (unsigned v = 0; v < face->n_vertices(); ++v) {
        const fem::Point x = face->vertex(v);
        if (x[2] < z0 - 1e-12 || x[2] > z1 + 1e-12 || !seen.insert(face->vertex_index(v)).second) continue;
        // The cell's own solution at its vertex (where separate bodies touch, a point lies in both).
        fem::Vector3 u;
        for (unsigned c = 0; c < 3; ++c) u[c] = body.solution()[face->vertex_dof_index(v, c)];
        const double rho2 = x[0] * x[0] + x[1] * x[1];
        auto& ring = rings[std::lround(x[2] * 1e9)];
        ring.first += (u[0] * x[0] + u[1] * x[1]) / rho2;
        ++ring.second;
      }
    }
  if (rings.size() < 2) return 0.0;
  double integral = 0.0, z_prev = 0.0, f_prev = 0.0;
  bool first = true;
  for (const auto& [z_nm, ring] : rings) {
    const double z = z_nm * 1e-9, f = ring.first / ring.second / axial_strain;
    if (profile) profile->emplace_back(z, f);
    if (!first) integral += 0.5 * (f + f_prev) * (z - z_prev);
    first = false;
    z_prev = z;
    f_prev = f;
  }
  return integral / (rings.rbegin()->first * 1e-9 - rings.begin()->first * 1e-9);
}

// The specimen between two steel platens, three bodies of one mesh (make_cylinder_stack) joined
// at their touching faces by ties: all three displacement components (bonded) or the axial one
// only (frictionless, with the specimen's in-plane rigid modes then held in the mean).
ApparentResponse steel_platen_stack(const ContinuumSpecimen& s, const SteelPlatens& platens, bool bonded, double axial_strain) {
  const double t = platens.thickness, H = s.height, R = s.radius;
  // Parts: 0 bottom platen, 1 specimen, 2 top platen; coarse cells about R / 2 along z.
  std::vector<fem::CylinderMeshSpec> parts(3);
  const double z[4] = {-t, 0.0, H, H + t};
  for (unsigned k = 0; k < 3; ++k) {
    parts[k].radius = R;
    parts[k].z_bottom = z[k];
    parts[k].z_top = z[k + 1];
    parts[k].axial_cells = std::max(1u, static_cast<unsigned>(std::lround((z[k + 1] - z[k]) / (0.5 * R))));
  }
  if (parts[1].axial_cells % 2 != 0) ++parts[1].axial_cells;  // a vertex ring at mid-height
  dealii::Triangulation<3> mesh;
  fem::make_cylinder_stack(mesh, parts, s.refinements);
  fem::ElasticBody body(mesh, s.degree, s.material);
  body.set_cell_material(0, platens.material);
  body.set_cell_material(2, platens.material);
  const double delta = axial_strain * H;
  const dealii::ComponentMask all(3, true);
  const auto bottom_ram = fem::stack_bottom_face(0), top_ram = fem::stack_top_face(2);
  body.add_displacement(bottom_ram, [](const fem::Point&) { return fem::Vector3(); }, all);
  body.add_displacement(top_ram, [delta](const fem::Point&) { return fem::Vector3({0.0, 0.0, -delta}); }, all);
  for (unsigned c = bonded ? 0 : 2; c < 3; ++c) {
    body.tie_component(fem::stack_bottom_face(1), fem::stack_top_face(0), c);
    body.tie_component(fem::stack_top_face(1), fem::stack_bottom_face(2), c);
  }
  // Sliding ends hold nothing across the axis: the specimen's in-plane translations and spin are
  // held in the mean over its bottom face, where the axisymmetric solution has none anyway.
  if (!bonded) body.hold_in_plane_rigid_modes(fem::stack_bottom_face(1));
  body.setup_system();
  body.assemble_system();
  body.solve();
  ApparentResponse r;
  r.n_dofs = body.n_dofs();
  const double force = -body.reaction(top_ram)[2];
  r.E = force / body.boundary_area(top_ram) / axial_strain;
  r.nu_hull_mean = hull_mean_radial(body, 0.0, H, axial_strain, &r.bulge, 1);
  // Mid-height: the vertex ring there (a point on the circle would lie outside the coarse
  // polygonal hull).
  for (const auto& [zz, f] : r.bulge)
    if (std::abs(zz - 0.5 * H) < 1e-9 * H) r.nu = f;
  double p_min = 1e300;
  for (const auto face : {fem::stack_bottom_face(1), fem::stack_top_face(1)})
    for (const double sn : body.normal_traction(face)) p_min = std::min(p_min, -sn);
  r.interface_pressure_min = p_min;
  r.interface_pressure_mean = force / body.boundary_area(fem::stack_top_face(1));
  return r;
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
  r.nu_hull_mean = hull_mean_radial(body, 0.0, s.height, axial_strain, &r.bulge);
  return r;
}

ApparentResponse steel_platen_compression(const ContinuumSpecimen& s, const SteelPlatens& platens, PlatenInterface c,
                                          double axial_strain) {
  const double t = platens.thickness, H = s.height, R = s.radius;
  ApparentResponse r;
  if (c == PlatenInterface::frictionless_series) {
    // One platen, back face (z = 0) held, unit-free pressure p on its contact face (z = t).
    dealii::Triangulation<3> mesh;
    fem::CylinderMeshSpec m;
    m.radius = R;
    m.z_bottom = 0.0;
    m.z_top = t;
    m.axial_cells = std::max(1u, static_cast<unsigned>(std::lround(t / (0.5 * R))));
    m.refinements = s.refinements;
    fem::make_cylinder_mesh(mesh, m);
    fem::ElasticBody platen(mesh, s.degree, platens.material);
    const double p = 1e6;
    platen.add_displacement(fem::bottom_face, [](const fem::Point&) { return fem::Vector3(); }, dealii::ComponentMask(3, true));
    platen.add_pressure(fem::top_face, p);
    platen.setup_system();
    platen.assemble_system();
    platen.solve();
    // Area-mean face approach from the work of the consistent face loads: u . F = -p A mean(u_z).
    const double work = platen.solution() * platen.system_rhs();
    const double w = work / (p * platen.boundary_area(fem::top_face)) / p;  // m/Pa
    const double compliance = 1.0 / s.material.E + 2.0 * w / H;
    r.E = 1.0 / compliance;
    r.nu = r.nu_hull_mean = s.material.nu * r.E / s.material.E;
    r.n_dofs = platen.n_dofs();
    return r;
  }
  return steel_platen_stack(s, platens, c == PlatenInterface::bonded, axial_strain);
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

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

// Mean radial strain u_r / r of the hull over z in [z0, z1]: vertex values averaged around each
// ring of vertices, then integrated along z with the trapezoid rule (a line integral over the
// piecewise linear profile).
double hull_mean_radial(const fem::ElasticBody& body, double z0, double z1,
                        std::vector<std::pair<double, double>>* profile = nullptr) {
  std::set<unsigned> seen;
  std::map<long, std::pair<double, int>> rings;  // z in nm -> (sum, count)
  for (const auto& cell : body.dof_handler().active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary() || face->boundary_id() != fem::hull) continue;
      for (unsigned v = 0; v < face->n_vertices(); ++v) {
        const fem::Point x = face->vertex(v);
        if (x[2] < z0 - 1e-12 || x[2] > z1 + 1e-12 || !seen.insert(face->vertex_index(v)).second) continue;
        const fem::Vector3 u = body.displacement_at(x);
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
    const double z = z_nm * 1e-9, f = ring.first / ring.second;
    if (profile) profile->emplace_back(z, f);
    if (!first) integral += 0.5 * (f + f_prev) * (z - z_prev);
    first = false;
    z_prev = z;
    f_prev = f;
  }
  return integral / (rings.rbegin()->first * 1e-9 - rings.begin()->first * 1e-9);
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
  r.nu_hull_mean = hull_mean_radial(body, 0.0, s.height, &r.bulge) / axial_strain;
  for (auto& [z, f] : r.bulge) f /= axial_strain;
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
  // Specimen and platens in one mesh: coarse axial cells that end on both interfaces.
  const long unit_t = std::lround(t / 1e-4), unit_h = std::lround(H / 1e-4);
  const double cell = 1e-4 * static_cast<double>(std::gcd(unit_t, unit_h));
  if (std::abs(unit_t * 1e-4 - t) > 1e-9 || std::abs(unit_h * 1e-4 - H) > 1e-9 || cell < 0.1 * R)
    throw std::invalid_argument("steel platens: thickness and height must be multiples of 0.1 mm with a common cell of at least R/10");
  dealii::Triangulation<3> mesh;
  fem::CylinderMeshSpec m;
  m.radius = R;
  m.z_bottom = -t;
  m.z_top = H + t;
  m.axial_cells = static_cast<unsigned>(std::lround((H + 2.0 * t) / cell));
  m.refinements = s.refinements;
  fem::make_cylinder_mesh(mesh, m);
  for (const auto& cell_it : mesh.active_cell_iterators()) {
    const double z = cell_it->center()[2];
    cell_it->set_material_id(z < 0.0 || z > H ? 1 : 0);
  }
  fem::ElasticBody body(mesh, s.degree, s.material);
  body.set_cell_material(1, platens.material);
  const double delta = axial_strain * H;
  const dealii::ComponentMask all(3, true);
  body.add_displacement(fem::bottom_face, [](const fem::Point&) { return fem::Vector3(); }, all);
  body.add_displacement(fem::top_face, [delta](const fem::Point&) { return fem::Vector3({0.0, 0.0, -delta}); }, all);
  body.setup_system();
  body.assemble_system();
  body.solve();
  r.n_dofs = body.n_dofs();
  const double force = -body.reaction(fem::top_face)[2];
  r.E = force / body.boundary_area(fem::top_face) / axial_strain;
  r.nu_hull_mean = hull_mean_radial(body, 0.0, H, &r.bulge) / axial_strain;
  for (auto& [z, f] : r.bulge) f /= axial_strain;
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

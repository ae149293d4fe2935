// The deal.II elasticity of fem/ against closed forms: the patch test (a linear displacement field
// is reproduced to round-off on a distorted mesh), uniform pressure on a free platen (axial
// displacement p h / E, radial expansion nu p r / E, exact FE balance of the support reaction), and
// the convergence rate on a manufactured solution (L2 error O(h^2) for Q1, O(h^3) for Q2).
#include "fem/cylinder_mesh.hpp"
#include "fem/elastic_body.hpp"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

using namespace fem;

namespace {

const ElasticMaterial steel{200e9, 0.3};

// u = A x + b with a full (non-symmetric) A: stretch, shear and rotation at once.
Vector3 linear_field(const Point& x) {
  const double a[3][3] = {{1e-4, 2e-5, -3e-5}, {-1e-5, -5e-5, 4e-5}, {3e-5, 1e-5, 2e-4}};
  Vector3 u({1e-6, -2e-6, 5e-7});
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) u[i] += a[i][j] * x[j];
  return u;
}

}  // namespace

class PatchTest : public ::testing::TestWithParam<unsigned> {};

TEST_P(PatchTest, LinearFieldIsReproducedOnADistortedMesh) {
  dealii::Triangulation<3> mesh;
  dealii::GridGenerator::subdivided_hyper_cube(mesh, 3, 0.0, 0.01);
  dealii::GridTools::distort_random(0.25, mesh, true, 42);  // interior vertices moved, boundary kept
  ElasticBody body(mesh, GetParam(), steel);
  body.add_displacement(0, linear_field, dealii::ComponentMask(3, true));
  body.setup_system();
  body.assemble_system();
  body.solve();
  const Point inner(0.0041, 0.0057, 0.0063);
  const Vector3 u = body.displacement_at(inner), exact = linear_field(inner);
  for (unsigned c = 0; c < 3; ++c) EXPECT_NEAR(u[c], exact[c], 1e-12 * 2e-6) << "component " << c;
  EXPECT_LT(body.l2_error(linear_field), 1e-12 * 1e-6 * 1e-3);  // |u| ~ 1e-6 m over a 1e-6 m^3 body
}

INSTANTIATE_TEST_SUITE_P(Q1AndQ2, PatchTest, ::testing::Values(1u, 2u));

class FreePlaten : public ::testing::TestWithParam<unsigned> {};

TEST_P(FreePlaten, UniformPressureGivesTheClosedFormDisplacements) {
  const double r = 10e-3, h = 8e-3, p = 100e6;
  dealii::Triangulation<3> mesh;
  make_cylinder_mesh(mesh, {r, 0.0, h, 2, 1});
  ElasticBody body(mesh, GetParam(), steel);
  // Pressure on the top face, frictionless support of the bottom face, and the three rigid-body
  // modes the support leaves (x, y translation, rotation about z) removed at two bottom vertices.
  body.add_traction(top_face, [p](const Point&) { return Vector3({0.0, 0.0, -p}); });
  dealii::ComponentMask z_only(3, false);
  z_only.set(2, true);
  body.add_displacement(bottom_face, [](const Point&) { return Vector3(); }, z_only);
  body.add_vertex_constraint(Point(0, 0, 0), 0, 0.0);
  body.add_vertex_constraint(Point(0, 0, 0), 1, 0.0);
  body.add_vertex_constraint(Point(r, 0, 0), 1, 0.0);
  body.setup_system();
  body.assemble_system();
  body.solve();
  const double E = steel.E, nu = steel.nu;
  const Vector3 top = body.displacement_at(Point(0, 0, h));
  EXPECT_NEAR(top[2] / (-p * h / E), 1.0, 1e-9);  // axial: p h / E
  const Vector3 side = body.displacement_at(Point(r, 0, 0.5 * h));
  EXPECT_NEAR(side[0] / (nu * p * r / E), 1.0, 1e-9);  // radial: nu p r / E
  // The support carries exactly the applied load (FE balance).
  const Vector3 applied = body.applied_traction_resultant(top_face);
  const Vector3 reaction = body.reaction(bottom_face);
  EXPECT_NEAR((reaction[2] + applied[2]) / applied[2], 0.0, 1e-9);
  // The face of a once-refined Q1 cylinder is a 16-gon-like polygon (90% of the circle).
  EXPECT_NEAR(-applied[2] / (p * M_PI * r * r), 1.0, GetParam() == 1 ? 0.11 : 1e-3);
  body.output_results(::testing::TempDir() + "free_platen.vtu");
}

INSTANTIATE_TEST_SUITE_P(Q1AndQ2, FreePlaten, ::testing::Values(1u, 2u));

// Manufactured solution u = a (sin ky sin kz, sin kz sin kx, sin kx sin ky): div u = 0 and
// Laplacian(u) = -2 k^2 u, so the body force f = 2 mu k^2 u holds it in equilibrium; u is
// prescribed on the whole boundary. (A polynomial field would be reproduced exactly by Q2.)
double manufactured_error(unsigned degree, unsigned refinements) {
  const double a = 1e-6, L = 0.01, k = M_PI / L;
  dealii::Triangulation<3> mesh;
  dealii::GridGenerator::hyper_cube(mesh, 0.0, L);
  mesh.refine_global(refinements);
  ElasticBody body(mesh, degree, steel);
  const auto exact = [a, k](const Point& x) {
    return Vector3({a * std::sin(k * x[1]) * std::sin(k * x[2]), a * std::sin(k * x[2]) * std::sin(k * x[0]),
                    a * std::sin(k * x[0]) * std::sin(k * x[1])});
  };
  const double mu = steel.mu();
  body.set_body_force([exact, mu, k](const Point& x) { return 2.0 * mu * k * k * exact(x); });
  body.add_displacement(0, exact, dealii::ComponentMask(3, true));
  body.setup_system();
  body.assemble_system();
  body.solve();
  return body.l2_error(exact);
}

TEST(Convergence, ManufacturedSolutionConvergesAtTheElementOrder) {
  for (const unsigned degree : {1u, 2u}) {
    const unsigned finest = degree == 1 ? 4 : 3;
    std::vector<double> errors;
    for (unsigned k = 1; k <= finest; ++k) errors.push_back(manufactured_error(degree, k));
    for (std::size_t k = 1; k < errors.size(); ++k) {
      const double rate = std::log2(errors[k - 1] / errors[k]);
      std::printf("Q%u refinement %zu -> %zu: L2 error %.3e -> %.3e, observed order %.3f\n", degree, k, k + 1,
                  errors[k - 1], errors[k], rate);
      if (k + 1 == errors.size()) {  // asymptotic range
        EXPECT_NEAR(rate, degree + 1.0, 0.15) << "Q" << degree;
      }
    }
  }
}

// Two bodies of one mesh (make_cylinder_stack) joined by ties.
class CylinderStack : public ::testing::TestWithParam<unsigned> {
protected:
  void make(dealii::Triangulation<3>& mesh, unsigned refinements) {
    std::vector<CylinderMeshSpec> parts(2);
    parts[0].z_bottom = -10e-3;
    parts[0].z_top = 0.0;
    parts[0].axial_cells = 2;
    parts[1].z_bottom = 0.0;
    parts[1].z_top = 16e-3;
    parts[1].axial_cells = 3;
    make_cylinder_stack(mesh, parts, refinements);
  }
};

TEST_P(CylinderStack, PartsStaySeparateBodiesWithTheirOwnFaces) {
  dealii::Triangulation<3> one, mesh;
  CylinderMeshSpec single;
  single.refinements = 0;
  make_cylinder_mesh(one, single);
  make(mesh, 0);
  // A layer of the coarse cylinder has as many vertices as `one` has per end; the touching faces
  // are duplicated, not shared.
  EXPECT_EQ(mesh.n_vertices(), one.n_vertices() / 2 * (3 + 4));
  std::set<dealii::types::boundary_id> ids;
  for (const auto& cell : mesh.active_cell_iterators())
    for (const auto& face : cell->face_iterators())
      if (face->at_boundary()) {
        ids.insert(face->boundary_id());
        if (face->boundary_id() == stack_top_face(0) || face->boundary_id() == stack_bottom_face(1))
          EXPECT_NEAR(face->center()[2], 0.0, 1e-15);
      }
  EXPECT_EQ(ids, (std::set<dealii::types::boundary_id>{hull, 1, 2, 3, 4}));
}

TEST_P(CylinderStack, FullyTiedBodiesPassThePatchTest) {
  // Tied in all components, two bodies are one: a linear field on the outer boundary is
  // reproduced to round-off in both, through the interface.
  dealii::Triangulation<3> mesh;
  make(mesh, 1);
  ElasticBody body(mesh, GetParam(), steel);
  const dealii::ComponentMask all(3, true);
  for (const dealii::types::boundary_id id : {dealii::types::boundary_id(hull), stack_bottom_face(0), stack_top_face(1)})
    body.add_displacement(id, linear_field, all);
  for (unsigned c = 0; c < 3; ++c) body.tie_component(stack_bottom_face(1), stack_top_face(0), c);
  body.setup_system();
  body.assemble_system();
  body.solve();
  EXPECT_LT(body.l2_error(linear_field), 1e-12 * 1e-6);  // field ~1e-6 m over a ~1e-6 m^3 body
}

TEST_P(CylinderStack, AxiallyTiedBodiesWithHeldInPlaneModesCarryUniaxialStress) {
  // Frictionless supports at the ends and a frictionless (axial-only) tie between the bodies; no
  // vertex lies on the axis of the coarse mesh, so each body's in-plane rigid modes are held in the
  // mean. The uniform uniaxial field u = (nu e x, nu e y, -e (z - z0)) is exact for Q1 and Q2 and
  // obeys every constraint, so it must come back, with the closed-form ram force E e A.
  dealii::Triangulation<3> mesh;
  make(mesh, 0);
  const ElasticMaterial rock{70e9, 0.25};
  ElasticBody body(mesh, GetParam(), rock);
  const double H = 26e-3, e = 1e-4, z0 = -10e-3;
  dealii::ComponentMask z_only(3, false);
  z_only.set(2, true);
  body.add_displacement(stack_bottom_face(0), [](const Point&) { return Vector3(); }, z_only);
  body.add_displacement(stack_top_face(1), [=](const Point&) { return Vector3({0.0, 0.0, -e * H}); }, z_only);
  body.tie_component(stack_bottom_face(1), stack_top_face(0), 2);
  body.hold_in_plane_rigid_modes(stack_bottom_face(0));
  body.hold_in_plane_rigid_modes(stack_bottom_face(1));
  body.setup_system();
  body.assemble_system();
  body.solve();
  const auto exact = [=](const Point& x) { return Vector3({0.25 * e * x[0], 0.25 * e * x[1], -e * (x[2] - z0)}); };
  EXPECT_LT(body.l2_error(exact), 1e-9 * e * H * std::sqrt(body.boundary_area(stack_top_face(1)) * H));
  const double force = -body.reaction(stack_top_face(1))[2];
  EXPECT_NEAR(force, rock.E * e * body.boundary_area(stack_top_face(1)), 1e-8 * force);
}

INSTANTIATE_TEST_SUITE_P(Q1AndQ2, CylinderStack, ::testing::Values(1u, 2u));

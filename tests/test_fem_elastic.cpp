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

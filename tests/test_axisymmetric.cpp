// The axisymmetric cylinder (fem/axisymmetric_cylinder) against closed forms: frictionless platens
// give the homogeneous uniaxial stress (exact for Q1 and Q2), bonded platens with nu = 0 have no
// lateral coupling (exact), and with nu > 0 the apparent modulus (above E: end restraint) converges
// with a stable observed order under mesh refinement graded at the platen edges.
#include "fem/axisymmetric_cylinder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace fem;

TEST(AxisymmetricCylinder, FrictionlessPlatensGiveTheMaterialModulus) {
  for (const unsigned degree : {1u, 2u}) {
    AxisymmetricCylinderProblem p;
    p.bonded_ends = false;
    p.degree = degree;
    p.global_refinements = 2;
    p.edge_refinements = 2;  // hanging nodes: still exact
    const AxisymmetricCylinderResult r = solve_axisymmetric_cylinder(p);
    EXPECT_NEAR(r.apparent_modulus / p.E, 1.0, 1e-10) << "Q" << degree;
    // U = 1/2 E eps^2 V for the uniaxial stress state.
    const double V = M_PI * p.radius * p.radius * p.height;
    EXPECT_NEAR(r.strain_energy / (0.5 * p.E * p.axial_strain * p.axial_strain * V), 1.0, 1e-10);
  }
}

TEST(AxisymmetricCylinder, BondedPlatensWithoutPoissonEffectGiveTheMaterialModulus) {
  AxisymmetricCylinderProblem p;
  p.nu = 0.0;
  p.global_refinements = 1;
  const AxisymmetricCylinderResult r = solve_axisymmetric_cylinder(p);
  EXPECT_NEAR(r.apparent_modulus / p.E, 1.0, 1e-10);
}

// End restraint stiffens: E_app > E. Uniform refinement, then grading at the edges, converge to one
// limit; the observed order of the energy is about 2 for Q1 on a graded mesh (less, ~1, with
// uniform refinement: the edge singularity); both limits agree to 1e-4.
TEST(AxisymmetricCylinder, BondedPlatensConvergeToOneLimitWithUniformAndGradedMeshes) {
  auto E = [](unsigned global, unsigned edge) {
    AxisymmetricCylinderProblem p;
    p.global_refinements = global;
    p.edge_refinements = edge;
    return solve_axisymmetric_cylinder(p).apparent_modulus;
  };
  auto extrapolate = [](double a, double b, double c, double& order) {
    order = std::log2(std::abs(b - a) / std::abs(c - b));
    return c + (c - b) / (std::pow(2.0, order) - 1.0);
  };
  double order_u = 0.0, order_g = 0.0;
  const double u = extrapolate(E(4, 0), E(5, 0), E(6, 0), order_u);
  const double g = extrapolate(E(3, 3), E(4, 4), E(5, 5), order_g);
  std::printf("uniform: limit %.8g (order %.3f); graded: limit %.8g (order %.3f)\n", u, order_u, g, order_g);
  EXPECT_GT(u, 70e9);
  EXPECT_NEAR(u / g, 1.0, 1e-4);
  EXPECT_GT(order_u, 0.5);
  EXPECT_GT(order_g, order_u);
}

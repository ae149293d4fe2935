// FCC lattice under small homogeneous strain against the closed-form cubic moduli
// (verification/fcc_elasticity.hpp). The outer layers are driven affinely, the interior is free and
// relaxed with local damping to static equilibrium; the Love-Weber stress of the interior spheres
// must match C : epsilon to a relative 1e-6.
#include "dem/contact_list.hpp"
#include "dem/packing.hpp"
#include "dem/simulation.hpp"
#include "verification/fcc_elasticity.hpp"
#include "verification/fcc_lattice_case.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

using namespace dem;
using verification::LatticeResult;
using verification::strain_lattice;

class FccLattice : public ::testing::TestWithParam<double> {};

TEST_P(FccLattice, UniaxialStrainGivesC11AndC12) {
  const double alpha = GetParam();
  // Geometric nonlinearity costs O(eps) and the round-off of the position updates O(1e-18 m / (eps l)):
  // 1e-7 balances them well below the 1e-6 tolerance.
  const double eps = -1e-7;
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e(2, 2) = eps;
  const LatticeResult r = strain_lattice(alpha, e);
  Parameters p;
  const double radius = 0.5e-3;
  const double kn = pi * p.contact.E_c * 2.0 * radius / 4.0;
  const verification::CubicModuli m = verification::fcc_moduli(kn, alpha * kn, radius);
  EXPECT_LT(r.max_interior_force, 1e-7 * r.max_bond_force) << "interior not in equilibrium";
  EXPECT_NEAR(r.stress(2, 2) / (m.C11 * eps), 1.0, 1e-6);
  // C12 vanishes for alpha = 1: compare against the larger stress scale.
  EXPECT_NEAR(r.stress(0, 0), m.C12 * eps, 1e-6 * std::abs(m.C11 * eps));
  EXPECT_NEAR(r.stress(1, 1), m.C12 * eps, 1e-6 * std::abs(m.C11 * eps));
  EXPECT_LT(std::abs(r.stress(0, 1)) + std::abs(r.stress(0, 2)) + std::abs(r.stress(1, 2)), 1e-6 * std::abs(m.C11 * eps));
}

TEST_P(FccLattice, ShearStrainGivesC44) {
  const double alpha = GetParam();
  const double gamma = 1e-7;
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e(0, 2) = e(2, 0) = 0.5 * gamma;
  const LatticeResult r = strain_lattice(alpha, e);
  Parameters p;
  const double radius = 0.5e-3;
  const double kn = pi * p.contact.E_c * 2.0 * radius / 4.0;
  const verification::CubicModuli m = verification::fcc_moduli(kn, alpha * kn, radius);
  EXPECT_NEAR(r.stress(0, 2) / (m.C44 * gamma), 1.0, 1e-6);
  EXPECT_NEAR(r.stress(2, 0) / (m.C44 * gamma), 1.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, FccLattice, ::testing::Values(0.0, 0.085, 0.3, 1.0));

TEST(FccClosedForm, ModuliMatchHandComputedValues) {
  // k_n = 1e8 N/m, k_s = 0.25e8, R = 1e-3 m, by hand:
  // C11 = 1.25e8 / (1.41421356e-3) = 8.8388348e10; C12 = 0.75e8 / 2.82842712e-3 = 2.6516504e10
  const verification::CubicModuli m = verification::fcc_moduli(1e8, 0.25e8, 1e-3);
  EXPECT_NEAR(m.C11, 8.8388348e10, 1e3);
  EXPECT_NEAR(m.C12, 2.6516504e10, 1e3);
  EXPECT_NEAR(m.C44, 4.4194174e10, 1e3);
  // nu = C12 / (C11 + C12) and E = (C11 - C12)(C11 + 2 C12) / (C11 + C12) along a cube axis.
  EXPECT_NEAR(m.nu_cube_axis, m.C12 / (m.C11 + m.C12), 1e-12);
  EXPECT_NEAR(m.E_cube_axis, (m.C11 - m.C12) * (m.C11 + 2 * m.C12) / (m.C11 + m.C12), 1e-3 * m.C11 * 1e-9);
}

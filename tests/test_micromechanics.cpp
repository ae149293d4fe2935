// The micromechanical estimates (Voigt, static) against values computed by hand.
#include "verification/micromechanics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace verification;

TEST(Voigt, IsotropicTensorProjectsOntoItsOwnModuli) {
  // lambda = 2, mu = 3: C_ijkl = lambda d_ij d_kl + mu (d_ik d_jl + d_il d_jk) -> K = 4, G = 3,
  // E = 9 K G / (3K + G) = 108 / 15 = 7.2, nu = (12 - 6) / 30 = 0.2.
  double C[3][3][3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          C[i][j][k][l] = 2.0 * (i == j) * (k == l) + 3.0 * ((i == k) * (j == l) + (i == l) * (j == k));
  const IsotropicEstimate e = isotropic_projection(C);
  EXPECT_NEAR(e.K, 4.0, 1e-12);
  EXPECT_NEAR(e.G, 3.0, 1e-12);
  EXPECT_NEAR(e.E, 7.2, 1e-12);
  EXPECT_NEAR(e.nu, 0.2, 1e-12);
}

TEST(Voigt, IsotropicFabricGivesTheClosedFormPoissonRatio) {
  // Many random normals: nu -> (1 - alpha) / (4 + alpha); K = N l^2 k_n / (9 V) exactly (shear
  // springs carry no volume change): by hand with N = 20000, l = 1, k_n = 1, V = 1: K = 2222.2...
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  const double alpha = 0.3;
  std::vector<Eigen::Vector3d> n;
  for (int c = 0; c < 20000; ++c) n.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  const std::vector<double> l(n.size(), 1.0), kn(n.size(), 1.0), ks(n.size(), alpha);
  const IsotropicEstimate e = voigt_estimate(n, l, kn, ks, 1.0);
  EXPECT_NEAR(e.K, 20000.0 / 9.0, 1e-9 * e.K);
  EXPECT_NEAR(e.nu, (1.0 - alpha) / (4.0 + alpha), 1e-12);  // the isotropic part: alpha alone
  EXPECT_NEAR(e.E_z / e.E, 1.0, 0.03);  // near-isotropic fabric: the axial value is close
}

TEST(Voigt, AxialModulusOfAFabricAlignedWithTheAxis) {
  // Contacts only along x, y, z (a simple cubic fabric): a shear spring adds nothing to C_zzzz or
  // C_xxzz (it only enters the shear block), so C_zzzz = k_n l^2 / V per z contact with no normal
  // coupling: E_z = 3 * 2 = 6 for two z contacts with k_n = 3, l = 1, V = 1, and nu_zx = 0.
  std::vector<Eigen::Vector3d> n = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                    Eigen::Vector3d::UnitZ()};
  const std::vector<double> l(4, 1.0), kn(4, 3.0), ks(4, 1.0);
  const IsotropicEstimate e = voigt_estimate(n, l, kn, ks, 1.0);
  EXPECT_NEAR(e.E_z, 6.0, 1e-12);
  EXPECT_NEAR(e.nu_zx, 0.0, 1e-12);
}

namespace {

// The 6 axes of the icosahedron: a spherical 5-design, so their fourth moments are exactly those of
// the sphere (<n_z^4> = 1/5, <n_x^2 n_z^2> = 1/15) and the fabric is exactly isotropic.
std::vector<Eigen::Vector3d> icosahedral_axes() {
  const double g = 0.5 * (1.0 + std::sqrt(5.0));
  std::vector<Eigen::Vector3d> n = {{0, 1, g}, {0, -1, g}, {1, g, 0}, {-1, g, 0}, {g, 0, 1}, {-g, 0, 1}};
  for (Eigen::Vector3d& v : n) v.normalize();
  return n;
}

}  // namespace

TEST(StaticEstimate, IsotropicFabricGivesTheClosedForms) {
  // By hand (header): E = 5 alpha N l^2 k_n / (3 V (2 + 3 alpha)), nu = (1 - alpha) / (2 + 3 alpha).
  // N = 6, l = 1.5, k_n = 2, V = 3, alpha = 0.3: E = 5 * 0.3 * 6 * 2.25 * 2 / (9 * 2.9) = 1.551724...,
  // nu = 0.7 / 2.9 = 0.241379...
  const std::vector<Eigen::Vector3d> n = icosahedral_axes();
  const std::vector<double> l(6, 1.5), kn(6, 2.0), ks(6, 0.6);
  const IsotropicEstimate e = static_estimate(n, l, kn, ks, 3.0);
  EXPECT_NEAR(e.E_z, 40.5 / 26.1, 1e-12);
  EXPECT_NEAR(e.nu_zx, 0.7 / 2.9, 1e-12);
  EXPECT_NEAR(e.E, 40.5 / 26.1, 1e-12);  // isotropic: the projection is the tensor itself
  EXPECT_NEAR(e.nu, 0.7 / 2.9, 1e-12);
  EXPECT_NEAR(e.K_hydrostatic, e.K, 1e-12 * e.K);
}

TEST(StaticEstimate, CoincidesWithVoigtForEqualSprings) {
  // alpha = 1: K_c = k_n I, uniform strain and uniform stress give the same contact forces, so the
  // two estimates are one tensor: E = N l^2 k_n / (3 V), nu = 0 (here 6 * 2.25 * 2 / 9 = 3).
  const std::vector<Eigen::Vector3d> n = icosahedral_axes();
  const std::vector<double> l(6, 1.5), kn(6, 2.0), ks(6, 2.0);
  const IsotropicEstimate s = static_estimate(n, l, kn, ks, 3.0);
  const IsotropicEstimate v = voigt_estimate(n, l, kn, ks, 3.0);
  EXPECT_NEAR(s.E_z, 3.0, 1e-12);
  EXPECT_NEAR(v.E_z, 3.0, 1e-12);
  EXPECT_NEAR(s.nu_zx, 0.0, 1e-12);
  EXPECT_NEAR(v.nu_zx, 0.0, 1e-12);
}

TEST(StaticEstimate, LiesBelowVoigtAndVanishesWithoutShearSprings) {
  const std::vector<Eigen::Vector3d> n = icosahedral_axes();
  const std::vector<double> l(6, 1.0), kn(6, 1.0), ks(6, 0.1), none(6, 0.0);
  EXPECT_LT(static_estimate(n, l, kn, ks, 1.0).E_z, voigt_estimate(n, l, kn, ks, 1.0).E_z);
  EXPECT_EQ(static_estimate(n, l, kn, none, 1.0).E_z, 0.0);
}

TEST(Voigt, IcosahedralFabricIsExactlyIsotropic) {
  // nu = (1 - alpha) / (4 + alpha) and K = N l^2 k_n / (9 V) = 6 / 9, exactly, with the
  // hydrostatic K of the full tensor equal to the isotropic one.
  const std::vector<Eigen::Vector3d> n = icosahedral_axes();
  const std::vector<double> l(6, 1.0), kn(6, 1.0), ks(6, 0.3);
  const IsotropicEstimate v = voigt_estimate(n, l, kn, ks, 1.0);
  EXPECT_NEAR(v.nu_zx, 0.7 / 4.3, 1e-12);
  EXPECT_NEAR(v.K, 6.0 / 9.0, 1e-12);
  EXPECT_NEAR(v.K_hydrostatic, 6.0 / 9.0, 1e-12);
}

#include "verification/micromechanics.hpp"

#include <Eigen/Dense>

namespace verification {

IsotropicEstimate isotropic_projection(const double C[3][3][3][3]) {
  // K = C_iijj / 9, G = (C_ijij - C_iijj / 3) / 10 (the projections onto the isotropic basis).
  double iijj = 0.0, ijij = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      iijj += C[i][i][j][j];
      ijij += C[i][j][i][j];
    }
  IsotropicEstimate e;
  e.K = iijj / 9.0;
  e.G = (ijij - iijj / 3.0) / 10.0;
  e.E = 9.0 * e.K * e.G / (3.0 * e.K + e.G);
  e.nu = (3.0 * e.K - 2.0 * e.G) / (2.0 * (3.0 * e.K + e.G));
  return e;
}

namespace {

// 3x3 index pairs of the 6-vector (Voigt notation: engineering shear strains).
constexpr int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};

// E_z and nu_zx of a 6x6 compliance (engineering strains).
void axial_moduli(const Eigen::Matrix<double, 6, 6>& S, IsotropicEstimate& e) {
  e.E_z = 1.0 / S(2, 2);
  e.nu_zx = -S(0, 2) / S(2, 2);
  e.K_hydrostatic = 1.0 / S.topLeftCorner<3, 3>().sum();
}

}  // namespace

IsotropicEstimate voigt_estimate(const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& lengths,
                                 const std::vector<double>& kn, const std::vector<double>& ks, double volume) {
  double C[3][3][3][3] = {};
  for (std::size_t c = 0; c < normals.size(); ++c) {
    const Eigen::Vector3d& n = normals[c];
    const double w = lengths[c] * lengths[c] / volume;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) {
            const double nnnn = n[i] * n[j] * n[k] * n[l];
            // delta_ik n_j n_l symmetrised over (i, j) and (k, l)
            const double shear = 0.25 * ((i == k) * n[j] * n[l] + (j == k) * n[i] * n[l] + (i == l) * n[j] * n[k] +
                                         (j == l) * n[i] * n[k]);
            C[i][j][k][l] += w * (kn[c] * nnnn + ks[c] * (shear - nnnn));
          }
  }
  IsotropicEstimate e = isotropic_projection(C);
  // 6 x 6 (Voigt notation, engineering shear strains) and its inverse for the axial modulus.
  Eigen::Matrix<double, 6, 6> M;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) M(a, b) = C[pair[a][0]][pair[a][1]][pair[b][0]][pair[b][1]];
  axial_moduli(M.inverse(), e);
  return e;
}

IsotropicEstimate static_estimate(const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& lengths,
                                  const std::vector<double>& kn, const std::vector<double>& ks, double volume) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  for (std::size_t c = 0; c < normals.size(); ++c) {
    if (!(ks[c] > 0.0)) return {};
    F += lengths[c] * lengths[c] * normals[c] * normals[c].transpose();
  }
  const Eigen::Matrix3d F_inv = F.inverse();
  double S4[3][3][3][3] = {};
  for (std::size_t c = 0; c < normals.size(); ++c) {
    const Eigen::Vector3d& n = normals[c];
    const Eigen::Vector3d g = F_inv * (lengths[c] * n);
    const Eigen::Matrix3d K_inv = n * n.transpose() / kn[c] + (Eigen::Matrix3d::Identity() - n * n.transpose()) / ks[c];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l)  // V K^-1_ik g_j g_l symmetrised over (i, j) and (k, l)
            S4[i][j][k][l] += 0.25 * volume *
                              (K_inv(i, k) * g[j] * g[l] + K_inv(j, k) * g[i] * g[l] + K_inv(i, l) * g[j] * g[k] +
                               K_inv(j, l) * g[i] * g[k]);
  }
  // Engineering strains: a shear row doubles the strain; a shear column sums sigma_kl and sigma_lk.
  Eigen::Matrix<double, 6, 6> S;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      S(a, b) = S4[pair[a][0]][pair[a][1]][pair[b][0]][pair[b][1]] * (a < 3 ? 1.0 : 2.0) * (b < 3 ? 1.0 : 2.0);
  const Eigen::Matrix<double, 6, 6> M = S.inverse();
  double C[3][3][3][3];
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      const int i = pair[a][0], j = pair[a][1], k = pair[b][0], l = pair[b][1];
      C[i][j][k][l] = C[j][i][k][l] = C[i][j][l][k] = C[j][i][l][k] = M(a, b);
    }
  IsotropicEstimate e = isotropic_projection(C);
  axial_moduli(S, e);
  return e;
}

}  // namespace verification

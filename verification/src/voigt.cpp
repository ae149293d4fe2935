#include "verification/voigt.hpp"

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
  const int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  Eigen::Matrix<double, 6, 6> M;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) M(a, b) = C[pair[a][0]][pair[a][1]][pair[b][0]][pair[b][1]];
  const Eigen::Matrix<double, 6, 6> S = M.inverse();
  e.E_z = 1.0 / S(2, 2);
  e.nu_zx = -S(0, 2) / S(2, 2);
  return e;
}

}  // namespace verification

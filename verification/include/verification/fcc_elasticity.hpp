// Closed-form elasticity of a face-centred-cubic lattice of equal spheres of radius R joined to their
// 12 nearest neighbours (bond length l = 2R) by normal springs k_n and shear springs k_s. Every
// sphere is a centre of inversion, so the deformation is affine and the moduli follow from summing
// bond contributions over the unit cell (cube side a = 2 sqrt(2) R, 24 bonds per cell):
//   C11 = (k_n + k_s) / (sqrt(2) R),  C12 = (k_n - k_s) / (2 sqrt(2) R),  C44 = C11 / 2,
//   along a cube axis: E = sqrt(2) (k_n / R) (1 + 3 alpha) / (3 + alpha),
//                      nu = (1 - alpha) / (3 + alpha),  alpha = k_s / k_n.
#pragma once

#include <cmath>

namespace verification {

struct CubicModuli {
  double C11, C12, C44;  // Pa
  double E_cube_axis;    // Pa
  double nu_cube_axis;
  double bulk_modulus;   // (C11 + 2 C12) / 3
};

inline CubicModuli fcc_moduli(double kn, double ks, double radius) {
  const double s2 = std::sqrt(2.0);
  CubicModuli m;
  m.C11 = (kn + ks) / (s2 * radius);
  m.C12 = (kn - ks) / (2.0 * s2 * radius);
  m.C44 = 0.5 * m.C11;
  const double alpha = ks / kn;
  m.E_cube_axis = s2 * (kn / radius) * (1.0 + 3.0 * alpha) / (3.0 + alpha);
  m.nu_cube_axis = (1.0 - alpha) / (3.0 + alpha);
  m.bulk_modulus = (m.C11 + 2.0 * m.C12) / 3.0;
  return m;
}

}  // namespace verification

// Micromechanical estimates of a bonded packing's elasticity from its own fabric (contact normals,
// branch vectors, springs): the Voigt (uniform strain) estimate, a rigorous upper bound, and the
// static (uniform stress) estimate.
//
// Voigt (uniform strain) estimate of a bonded packing's stiffness from its own fabric: every
// contact c, with unit normal n, branch length l = |x_b - x_a| and springs k_n, k_s, strained
// affinely with the assembly (no particle rotation, no relaxation) gives
//   C_ijkl = (1/V) sum_c l^2 [ k_n n_i n_j n_k n_l + k_s (delta_ik n_j n_l - n_i n_j n_k n_l) ]
// (symmetrised). By minimum complementary energy the compliance of the real packing exceeds this
// tensor's inverse, so E along any axis (E_z below) lies under the Voigt value. Its isotropic part
// depends on alpha alone (nu = (1 - alpha) / (4 + alpha)) whatever the fabric. Non-affine relaxation can only lower the energy, so the packing's true E and K lie
// below the isotropic E and K of this tensor; nu is not bounded. For an isotropic fabric
// nu_Voigt = (1 - alpha) / (4 + alpha), alpha = k_s / k_n.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace verification {

struct IsotropicEstimate {
  double K = 0.0, G = 0.0, E = 0.0, nu = 0.0;  // Pa, Pa, Pa, -: the isotropic part
  double E_z = 0.0;   // Pa, Young's modulus along z of the full (anisotropic) tensor, 1 / S_zzzz:
                      // the rigorous bound for a test loaded along the specimen axis
  double nu_zx = 0.0; // -S_xxzz / S_zzzz
  double K_hydrostatic = 0.0;  // Pa, 1 / S_iijj of the full tensor: the bulk modulus under
                               // hydrostatic stress (Voigt: the rigorous bound for that test)
};

// normals (unit), branch lengths (m), kn, ks (N/m) of the contacts; volume in m^3.
IsotropicEstimate voigt_estimate(const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& lengths,
                                 const std::vector<double>& kn, const std::vector<double>& ks, double volume);

// Static (uniform stress, Liao et al. 1997's "static hypothesis") estimate: under a mean stress
// sigma the contact forces are f^c = V sigma F^-1 l^c, F = sum_c l^c (x) l^c (this satisfies
// sigma = (1/V) sum_c f^c (x) l^c exactly), the contact displacements d^c = K_c^-1 f^c with
// K_c = k_n n n + k_s (I - n n), and the strain follows from the complementary energy,
//   S_ijkl = V sum_c K_c^-1_ik g_j g_l   (g = F^-1 l^c, symmetrised over (ij) and (kl)).
// The least-squares (best-fit) strain of the displacements d^c gives the same tensor, so the two
// natural closures of Liao's best-fit hypothesis collapse onto this estimate; it is not a bound
// (the static forces do not balance sphere by sphere). For an isotropic fabric of N contacts of
// one length l: E = 5 alpha N l^2 k_n / (3 V (2 + 3 alpha)), nu = (1 - alpha) / (2 + 3 alpha).
// k_s = 0 has no finite static compliance: the estimate is then all zero.
IsotropicEstimate static_estimate(const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& lengths,
                                  const std::vector<double>& kn, const std::vector<double>& ks, double volume);

// Isotropic part of a (minor- and major-symmetrised) fourth-order tensor given as 3x3x3x3.
IsotropicEstimate isotropic_projection(const double C[3][3][3][3]);

}  // namespace verification

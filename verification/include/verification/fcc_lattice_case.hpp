// The FCC lattice case: a 6 x 6 x 6-cell block of equal bonded spheres whose outer layers are
// driven along an affine strain path while the interior relaxes (local damping) to static
// equilibrium; the Love-Weber stress of the interior spheres is compared with the closed-form
// cubic moduli (fcc_elasticity.hpp). Used by the tests and by `verify --suite elastic`.
#pragma once

#include <Eigen/Core>

namespace verification {

struct LatticeResult {
  Eigen::Matrix3d stress;     // Pa, tension positive, mean over interior spheres
  double max_interior_force;  // N
  double max_bond_force;      // N
};

constexpr double fcc_case_radius = 0.5e-3;  // m

// E_c is the default (seed) particle modulus; relax_steps of local-damped relaxation after the ramp.
LatticeResult strain_lattice(double ks_kn, const Eigen::Matrix3d& strain, int relax_steps = 30000);

}  // namespace verification

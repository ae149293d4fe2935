// Case 1: the FCC lattice of equal spheres against its closed-form cubic moduli (DESIGN.md) at
// the input K_s/K_n, by straining the lattice on the DEM engine (verification/fcc_lattice_case).
#include "suite.hpp"

#include "dem/parameters.hpp"
#include "verification/fcc_elasticity.hpp"
#include "verification/fcc_lattice_case.hpp"

namespace verify {

void lattice_cases(Suite& suite, Context& ctx) {
  const dem::Parameters& p = ctx.p;
  const double alpha = p.contact.ks_kn, eps = -1e-7, r = verification::fcc_case_radius;
  const double kn = dem::pi * p.contact.E_c * 2.0 * r / 4.0;
  const verification::CubicModuli m = verification::fcc_moduli(kn, alpha * kn, r);
  const std::string src = "closed form, FCC of equal spheres (DESIGN.md; verification/fcc_elasticity.hpp)";
  const int steps = ctx.quick ? 30000 : 40000;
  auto t0 = std::chrono::steady_clock::now();
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e(2, 2) = eps;
  const verification::LatticeResult u = verification::strain_lattice(alpha, e, steps);
  const double t_u = since(t0);
  suite.add({"fcc_lattice_C11", "sigma_zz / eps_zz (Pa)", m.C11, src, u.stress(2, 2) / eps, 1e-6}, t_u);
  suite.add({"fcc_lattice_C12", "sigma_xx / eps_zz (Pa), tolerance on the C11 scale", m.C12, src,
             u.stress(0, 0) / eps, 1e-6 * m.C11, Judge::absolute});
  t0 = std::chrono::steady_clock::now();
  e.setZero();
  e(0, 2) = e(2, 0) = 0.5e-7;
  const verification::LatticeResult s = verification::strain_lattice(alpha, e, steps);
  suite.add({"fcc_lattice_C44", "sigma_xz / gamma_xz (Pa)", m.C44, src, s.stress(0, 2) / 1e-7, 1e-6}, since(t0));
}

}  // namespace verify

// Case 1: two bonded spheres against the paper's contact law (Eqs 1, 2, 4), and the FCC lattice of equal spheres against its closed-form cubic moduli (DESIGN.md) at
// the input K_s/K_n, by straining the lattice on the DEM engine (verification/fcc_lattice_case).
#include "suite.hpp"

#include "dem/parameters.hpp"
#include "verification/fcc_elasticity.hpp"
#include "verification/fcc_lattice_case.hpp"
#include "verification/two_sphere_case.hpp"

#include "dem/contact_law.hpp"

namespace verify {

void lattice_cases(Suite& suite, Context& ctx) {
  const dem::Parameters& p = ctx.p;
  {
    const auto t0 = std::chrono::steady_clock::now();
    const verification::TwoSphereResult t = verification::two_sphere_case(p);
    const double kn = dem::normal_stiffness(p.contact.E_c, t.equilibrium_distance);
    const double limit = p.contact.tensile_strength * dem::contact_area(t.radius, t.radius);
    suite.add({"two_sphere_normal_stiffness", "bond force / approach (N/m), D_eq = 2.1 R", kn,
               "Eq. 1: K_n = pi E_c D_eq / 4", t.normal_stiffness, 1e-6}, since(t0));
    suite.add({"two_sphere_shear_stiffness", "tangential force / slide (N/m)", p.contact.ks_kn * kn,
               "Eq. 2: K_s = (K_s/K_n) K_n", t.shear_stiffness, 1e-6});
    suite.add({"two_sphere_tensile_failure", "largest tensile force carried before the bond broke (N)", limit,
               "Eq. 4: T A_c, A_c = pi ((Ra + Rb) / 2)^2 (tolerance: one stretching step, 1e-5)",
               t.tensile_break_force, 2e-5});
  }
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

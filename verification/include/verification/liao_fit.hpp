// The micro-to-macro fits of Section 4.1 (Eqs 7 and 8). Following Liao et al. (1997), the paper
// fits the macro modulus and Poisson's ratio of a packing against the spring ratio alpha = K_s/K_n
// with rational forms,
//   E  / E_c = A (a + b alpha) / (1 + c alpha)        (Eq. 7: A = 2.43, a = 0.209, b = 1.206, c = 1.735)
//   nu       = B (d - e alpha) / (1 + f alpha)        (Eq. 8: B = 0.96, d = 0.39, e = 0.10, f = 4.84)
// with E linear in E_c and nu independent of it. The prefactors A, B are not identifiable apart
// from the numerators, so each form is fitted as y = (p0 + p1 alpha) / (1 + p2 alpha) by
// nonlinear least squares (Eigen's Levenberg-Marquardt, analytic Jacobian); the paper's
// coefficients expand to p = (A a, A b, c) and (B d, -B e, f).
// Inversion: nu(alpha) = nu* gives alpha = (p0 - nu*) / (nu* p2 - p1), then E_c = E* / (E/E_c)(alpha).
#pragma once

#include <string>
#include <vector>

namespace verification {

struct RationalForm {
  double p0 = 0.0, p1 = 0.0, p2 = 0.0;
  double operator()(double alpha) const { return (p0 + p1 * alpha) / (1.0 + p2 * alpha); }
};

inline RationalForm paper_eq7() { return {2.43 * 0.209, 2.43 * 1.206, 1.735}; }  // E / E_c
inline RationalForm paper_eq8() { return {0.96 * 0.39, -0.96 * 0.10, 4.84}; }    // nu

struct RationalFit {
  RationalForm form;
  double rms_residual = 0.0;      // same unit as y
  double max_abs_residual = 0.0;
  int status = 0;                 // Eigen::LevenbergMarquardtSpace::Status
  bool converged = false;
};

// Least-squares fit of y(alpha); needs at least three distinct alpha values.
RationalFit fit_rational(const std::vector<double>& alpha, const std::vector<double>& y);

struct LiaoInversion {
  double E_c = 0.0;     // Pa
  double ks_kn = 0.0;
  bool feasible = false;
  std::string reason;   // why not, when not feasible
};

// Micro parameters for the target macro E (Pa) and nu, within alpha in [alpha_min, alpha_max]
// (the swept range: the fit says nothing outside it). A nu out of reach is not inverted
// (feasible false, the reason says by how much): alpha is then held at the end of the range whose
// nu is nearest the target, and E_c still gives E there.
LiaoInversion invert_liao(const RationalForm& E_over_Ec, const RationalForm& nu, double E, double nu_target,
                          double alpha_min, double alpha_max);

}  // namespace verification

#include "verification/liao_fit.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace verification {

namespace {

struct RationalResidual : Eigen::DenseFunctor<double> {
  RationalResidual(const std::vector<double>& a, const std::vector<double>& y)
      : Eigen::DenseFunctor<double>(3, static_cast<int>(a.size())), alpha(a), value(y) {}
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    for (std::size_t i = 0; i < alpha.size(); ++i)
      r[static_cast<Eigen::Index>(i)] = (p[0] + p[1] * alpha[i]) / (1.0 + p[2] * alpha[i]) - value[i];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& J) const {
    for (std::size_t i = 0; i < alpha.size(); ++i) {
      const double a = alpha[i], d = 1.0 + p[2] * a;
      const auto row = static_cast<Eigen::Index>(i);
      J(row, 0) = 1.0 / d;
      J(row, 1) = a / d;
      J(row, 2) = -a * (p[0] + p[1] * a) / (d * d);
    }
    return 0;
  }
  const std::vector<double>& alpha;
  const std::vector<double>& value;
};

}  // namespace

RationalFit fit_rational(const std::vector<double>& alpha, const std::vector<double>& y) {
  if (alpha.size() != y.size()) throw std::invalid_argument("fit_rational: alpha and y differ in length");
  if (std::set<double>(alpha.begin(), alpha.end()).size() < 3)
    throw std::invalid_argument("fit_rational: needs at least three distinct K_s/K_n values");
  // Start from the straight line through the end points (p2 = 0): a well-posed initial guess.
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    if (alpha[i] < alpha[lo]) lo = i;
    if (alpha[i] > alpha[hi]) hi = i;
  }
  Eigen::VectorXd p(3);
  p[1] = (y[hi] - y[lo]) / (alpha[hi] - alpha[lo]);
  p[0] = y[lo] - p[1] * alpha[lo];
  p[2] = 0.0;
  RationalResidual f(alpha, y);
  Eigen::LevenbergMarquardt<RationalResidual> lm(f);
  lm.setMaxfev(2000);
  const auto status = lm.minimize(p);
  RationalFit fit;
  fit.form = {p[0], p[1], p[2]};
  fit.status = static_cast<int>(status);
  fit.converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall;
  double ss = 0.0;
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    const double r = fit.form(alpha[i]) - y[i];
    ss += r * r;
    fit.max_abs_residual = std::max(fit.max_abs_residual, std::abs(r));
  }
  fit.rms_residual = std::sqrt(ss / static_cast<double>(alpha.size()));
  return fit;
}

LiaoInversion invert_liao(const RationalForm& E_over_Ec, const RationalForm& nu, double E, double nu_target,
                          double alpha_min, double alpha_max) {
  LiaoInversion inv;
  std::ostringstream why;
  const double den = nu_target * nu.p2 - nu.p1;
  const double alpha = den == 0.0 ? NAN : (nu.p0 - nu_target) / den;
  if (den == 0.0) {
    why << "the fitted nu(K_s/K_n) never reaches the target";
  } else if (!(alpha >= alpha_min && alpha <= alpha_max)) {
    why << "nu = " << nu_target << " needs K_s/K_n = " << alpha << ", outside the swept [" << alpha_min << ", "
        << alpha_max << "] (the fitted nu spans " << nu(alpha_max) << " to " << nu(alpha_min) << ")";
  } else if (!(E_over_Ec(alpha) > 0.0)) {
    why << "the fitted E/E_c is not positive at the inverted K_s/K_n";
  }
  inv.reason = why.str();
  inv.feasible = inv.reason.empty();
  // Out of reach: alpha held at the end of the range whose nu is nearest the target.
  inv.ks_kn = inv.feasible ? alpha
                           : (std::abs(nu(alpha_min) - nu_target) < std::abs(nu(alpha_max) - nu_target) ? alpha_min : alpha_max);
  inv.E_c = E / E_over_Ec(inv.ks_kn);
  return inv;
}

}  // namespace verification

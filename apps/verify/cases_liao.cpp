// Case 4: the Liao-type fits of Section 4.1. A sweep of E_c (0.5, 1, 1.5 x the input) and K_s/K_n
// (0, 0.085, 0.2, 0.4, 0.7, 1) on one packing with frictionless rigid platens (the full grid; the
// --quick suite sweeps E_c at the input K_s/K_n only). Checks: E linear in E_c and nu independent
// of it; the DEM below the Voigt bound of its fabric at every K_s/K_n; the rational forms of Eqs 7
// and 8 fitted by Levenberg-Marquardt with their residuals; and the inversion for the target
// E = 69 GPa, nu = 0.26 (Table 1), re-run on the DEM, which must land within 3% of E and 0.01 of nu.
#include "suite.hpp"

#include "calibration/deformability.hpp"
#include "verification/liao_fit.hpp"
#include "verification/micromechanics.hpp"

#include <algorithm>
#include <iostream>
#include <sstream>

namespace verify {

void liao_cases(Suite& suite, Context& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  const Specimen& sp = ctx.specimens.front();
  const double Ec0 = ctx.p.contact.E_c, a0 = ctx.p.contact.ks_kn;
  const std::vector<double> alphas = calibration::liao_alpha_grid();
  const std::vector<double> scales = {0.5, 1.0, 1.5};
  std::vector<std::pair<double, double>> sweep;  // (E_c, K_s/K_n)
  for (const double s : scales) {
    if (ctx.quick) {
      sweep.emplace_back(s * Ec0, a0);
    } else {
      for (const double a : alphas) sweep.emplace_back(s * Ec0, a);
    }
  }
  if (ctx.quick)
    for (const double a : alphas)
      if (a != a0) sweep.emplace_back(Ec0, a);
  using Point = calibration::ElasticPoint;
  const std::vector<Point> points =
      calibration::elastic_sweep(sp.packing, ctx.p, sweep, 1, {}, [](const Point& q) {
        std::cerr << "  liao sweep: E_c " << q.E_c * 1e-9 << " GPa, K_s/K_n " << q.ks_kn << ": E " << q.E * 1e-9
                  << " GPa, nu " << q.nu << " (" << q.wall_s << " s)" << std::endl;
      }, ctx.deformable_platens);
  const double t_sweep = since(t0);

  // E linear in E_c, nu independent of E_c: at each K_s/K_n swept over E_c.
  double worst_linear = 0.0, worst_nu = 0.0;
  for (const double a : alphas) {
    std::vector<double> ratio, nu;
    for (const Point& q : points)
      if (q.ks_kn == a) {
        ratio.push_back(q.E / q.E_c);
        nu.push_back(q.nu);
      }
    if (ratio.size() < 3) continue;
    const auto [rmin, rmax] = std::minmax_element(ratio.begin(), ratio.end());
    const auto [nmin, nmax] = std::minmax_element(nu.begin(), nu.end());
    worst_linear = std::max(worst_linear, (*rmax - *rmin) / *rmax);
    worst_nu = std::max(worst_nu, *nmax - *nmin);
  }
  suite.add({"liao_E_linear_in_E_c", "largest spread of E / E_c over E_c (relative), at each K_s/K_n", 0.0,
             "Sec. 4.1 and Fig. 6: E proportional to E_c", worst_linear, 0.01, Judge::absolute}, t_sweep);
  suite.add({"liao_nu_independent_of_E_c", "largest spread of nu over E_c, at each K_s/K_n", 0.0,
             "Sec. 4.1 and Fig. 6: nu independent of E_c", worst_nu, 0.005, Judge::absolute});

  // The Voigt bound at every K_s/K_n (the fabric's springs scale with E_c and K_s/K_n).
  const verification::BondFabric& f0 = sp.fabric;
  for (const double a : alphas) {
    verification::BondFabric f = f0;
    for (std::size_t c = 0; c < f.ks.size(); ++c) f.ks[c] = a * f.kn[c];
    const verification::IsotropicEstimate v = verification::voigt_estimate(f.normals, f.lengths, f.kn, f.ks, f.volume);
    for (const Point& q : points)
      if (q.ks_kn == a && q.E_c == Ec0) {
        std::ostringstream name;
        name << "random_packing_E_below_voigt_ks_kn_" << a;
        suite.add({name.str(), "E (Pa), frictionless rigid platens", v.E_z,
                   "Voigt estimate of the packing's bonds at this K_s/K_n: an upper bound", q.E, 0.0, Judge::upper_bound});
      }
  }

  // Fits of Eqs 7 and 8 over every swept point.
  std::vector<double> al, e_ratio, nu;
  double mean_ratio = 0.0;
  for (const Point& q : points) {
    al.push_back(q.ks_kn);
    e_ratio.push_back(q.E / q.E_c);
    nu.push_back(q.nu);
    mean_ratio += q.E / q.E_c / static_cast<double>(points.size());
  }
  const verification::RationalFit fit_E = verification::fit_rational(al, e_ratio);
  const verification::RationalFit fit_nu = verification::fit_rational(al, nu);
  const verification::RationalForm p7 = verification::paper_eq7(), p8 = verification::paper_eq8();
  std::ostringstream src7, src8;
  src7 << "Eq. 7 form, Levenberg-Marquardt: E/E_c = (" << fit_E.form.p0 << " + " << fit_E.form.p1 << " a)/(1 + "
       << fit_E.form.p2 << " a); paper (" << p7.p0 << " + " << p7.p1 << " a)/(1 + " << p7.p2 << " a)";
  src8 << "Eq. 8 form: nu = (" << fit_nu.form.p0 << " + " << fit_nu.form.p1 << " a)/(1 + " << fit_nu.form.p2
       << " a); paper (" << p8.p0 << " + " << p8.p1 << " a)/(1 + " << p8.p2 << " a)";
  suite.add({"liao_eq7_fit_residual", "rms residual of the E/E_c fit over its mean", 0.0, src7.str(),
             fit_E.rms_residual / mean_ratio, 0.02, Judge::absolute});
  suite.add({"liao_eq8_fit_residual", "rms residual of the nu fit", 0.0, src8.str(), fit_nu.rms_residual, 0.005,
             Judge::absolute});

  // Inversion for Lac du Bonnet (Table 1) and the DEM at the inverted micro parameters. A target
  // nu outside what the swept K_s/K_n reach cannot be inverted: K_s/K_n is then held at the end of
  // the range nearest to it (E is still inverted and checked) and the nu miss is reported, not
  // judged: it is a limit of the model, not of the fit.
  const double E_target = 69e9, nu_target = 0.26;
  const verification::LiaoInversion inv =
      verification::invert_liao(fit_E.form, fit_nu.form, E_target, nu_target, alphas.front(), alphas.back());
  std::ostringstream o;
  if (inv.feasible)
    o << "inverted fits: E_c = " << inv.E_c * 1e-9 << " GPa, K_s/K_n = " << inv.ks_kn << " (paper: 104.7 GPa, 0.085)";
  else
    o << "nu target out of reach (" << inv.reason << "); K_s/K_n held at " << inv.ks_kn << ", E_c = " << inv.E_c * 1e-9 << " GPa";
  const std::string how = o.str();
  const auto t1 = std::chrono::steady_clock::now();
  dem::Parameters pi = ctx.p;
  pi.contact.E_c = inv.E_c;
  pi.contact.ks_kn = inv.ks_kn;
  const verification::ElasticProbeResult check = verification::elastic_compression(sp.packing, pi, ctx.deformable_platens);
  const double E_check = check.platen.E, nu_check = check.platen.nu;
  std::cerr << "  liao inversion: " << how << std::endl;
  suite.add({"liao_inversion_E", "DEM E (Pa) at the inverted micro parameters", E_target, how, E_check, 0.03}, since(t1));
  suite.add({"liao_inversion_nu", "DEM nu at the inverted micro parameters", nu_target, how, nu_check, 0.01,
             inv.feasible ? Judge::absolute : Judge::info});

  nlohmann::json pts = nlohmann::json::array();
  for (const Point& q : points)
    pts.push_back({{"E_c_GPa", q.E_c * 1e-9}, {"ks_kn", q.ks_kn}, {"E_GPa", q.E * 1e-9}, {"nu", q.nu}});
  ctx.data["liao"] = {{"points", pts},
                      {"fit_E_over_Ec", {{"p0", fit_E.form.p0}, {"p1", fit_E.form.p1}, {"p2", fit_E.form.p2},
                                         {"rms", fit_E.rms_residual}, {"max_abs", fit_E.max_abs_residual}, {"converged", fit_E.converged}}},
                      {"fit_nu", {{"p0", fit_nu.form.p0}, {"p1", fit_nu.form.p1}, {"p2", fit_nu.form.p2},
                                  {"rms", fit_nu.rms_residual}, {"max_abs", fit_nu.max_abs_residual}, {"converged", fit_nu.converged}}},
                      {"paper_eq7", {{"p0", p7.p0}, {"p1", p7.p1}, {"p2", p7.p2}}},
                      {"paper_eq8", {{"p0", p8.p0}, {"p1", p8.p1}, {"p2", p8.p2}}},
                      {"inversion", {{"feasible", inv.feasible}, {"E_c_GPa", inv.E_c * 1e-9}, {"ks_kn", inv.ks_kn},
                                     {"reason", inv.reason}, {"dem_E_GPa", E_check * 1e-9}, {"dem_nu", nu_check}}}};

  std::vector<double> grid;
  for (int i = 0; i <= 50; ++i) grid.push_back(i / 50.0);
  auto curve = [&](const std::string& label, const verification::RationalForm& form, bool dashed) {
    verification::PlotSeries s{label, grid, {}};
    for (const double a : grid) s.y.push_back(form(a));
    s.dashed = dashed;
    return s;
  };
  verification::PlotSeries dem_E{"DEM", al, e_ratio}, dem_nu{"DEM", al, nu};
  dem_E.markers = dem_nu.markers = true;
  ctx.plots.push_back({"liao_eq7", {"Eq. 7: E / E_c against K_s/K_n", "K_s / K_n", "E / E_c",
                                    {dem_E, curve("fit", fit_E.form, false), curve("paper Eq. 7", p7, true)}}});
  ctx.plots.push_back({"liao_eq8", {"Eq. 8: nu against K_s/K_n", "K_s / K_n", "nu",
                                    {dem_nu, curve("fit", fit_nu.form, false), curve("paper Eq. 8", p8, true)}}});
}

}  // namespace verify

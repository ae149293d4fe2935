#include "suite.hpp"

#include "dem/packing.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace verify {

std::string judge_name(Judge j) {
  switch (j) {
    case Judge::relative: return "relative";
    case Judge::absolute: return "absolute";
    case Judge::lower_bound: return "lower_bound";
    case Judge::upper_bound: return "upper_bound";
    case Judge::info: return "info";
  }
  return "?";
}

void Suite::add(Case c, double wall_s) {
  const double err = c.judge == Judge::absolute ? std::abs(c.measured - c.reference)
                                                : std::abs(c.measured - c.reference) / std::max(std::abs(c.reference), 1e-300);
  const bool finite = std::isfinite(c.measured);
  switch (c.judge) {
    case Judge::relative:
    case Judge::absolute: c.pass = finite && err <= c.tolerance; break;
    case Judge::lower_bound: c.pass = finite && c.measured >= c.reference; break;
    case Judge::upper_bound: c.pass = finite && c.measured <= c.reference; break;
    case Judge::info: c.pass = true; break;
  }
  c.wall_s = wall_s;
  std::cerr << std::left << std::setw(50) << c.name << (c.judge == Judge::info ? " info " : c.pass ? " pass " : " FAIL ")
            << std::setprecision(6) << c.measured << " vs " << c.reference << " (" << judge_name(c.judge);
  if (c.judge == Judge::relative || c.judge == Judge::absolute) std::cerr << " " << c.tolerance;
  std::cerr << ", " << std::setprecision(3) << wall_s << " s)" << std::endl;
  cases_.push_back(std::move(c));
}

int Suite::failed() const {
  int n = 0;
  for (const Case& c : cases_) n += !c.pass;
  return n;
}

namespace {

template <class F>
std::pair<double, double> mean_std(const std::vector<Specimen>& s, F value) {
  double m = 0.0;
  for (const Specimen& x : s) m += value(x);
  m /= static_cast<double>(std::max<std::size_t>(1, s.size()));
  double v = 0.0;
  for (const Specimen& x : s) v += (value(x) - m) * (value(x) - m);
  return {m, s.size() > 1 ? std::sqrt(v / static_cast<double>(s.size() - 1)) : 0.0};
}

}  // namespace

double Context::E_mean() const { return mean_std(specimens, [](const Specimen& s) { return s.frictionless.platen.E; }).first; }
double Context::E_std() const { return mean_std(specimens, [](const Specimen& s) { return s.frictionless.platen.E; }).second; }
double Context::nu_mean() const { return mean_std(specimens, [](const Specimen& s) { return s.frictionless.platen.nu; }).first; }
double Context::nu_std() const { return mean_std(specimens, [](const Specimen& s) { return s.frictionless.platen.nu; }).second; }

double Context::tolerance_E() const { return std::max(0.02, 2.0 * E_std() / E_mean()); }
double Context::tolerance_nu() const { return std::max(0.01, 2.0 * nu_std()); }

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void specimen_setup(Context& ctx) {
  // A packing loaded from a file is one specimen; otherwise consecutive seeds give the scatter.
  const int n_seeds = !ctx.p.specimen.file.empty() ? 1 : ctx.quick ? 2 : 3;
  for (int k = 0; k < n_seeds; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    Specimen s;
    dem::Parameters p = ctx.p;
    s.seed = p.specimen.seed + static_cast<std::uint64_t>(k);
    p.specimen.seed = s.seed;
    s.packing = dem::make_specimen(p);
    s.fabric = verification::bond_fabric(s.packing, p);
    s.frictionless = verification::elastic_compression(s.packing, p, ctx.deformable_platens);
    std::cerr << "  specimen seed " << s.seed << ": frictionless rigid platens E " << std::setprecision(4)
              << s.frictionless.platen.E * 1e-9 << " GPa, nu " << s.frictionless.platen.nu << " ("
              << std::setprecision(3) << since(t0) << " s: packing and probe, " << s.frictionless.loading_steps
              << " + " << s.frictionless.hold_steps << " steps)" << std::endl;
    ctx.specimens.push_back(std::move(s));
  }
}

}  // namespace verify

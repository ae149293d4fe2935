// verify: the verification harness. `verify --suite elastic [--quick] [--set k=v]... --out DIR`
// runs every case of the suite, writes DIR/report.json (suite, inputs, cases with name, quantity,
// reference, reference_source, measured, tolerance, pass, wall_s) and DIR/report.md, prints a line
// per case, and exits 1 when a case fails (2 on bad input).
//
// Cases so far (issue 5 lists the rest): the FCC lattice against its closed-form cubic moduli at
// the input K_s/K_n, and continuum FEM references of the 16 x 32 mm cylinder (frictionless rigid
// platens: exact homogeneous solution; hydrostatic pressure: Lame; bonded platens: end restraint
// with mesh convergence, observed order and Richardson error estimate).
#include "dem/input.hpp"
#include "verification/continuum_cases.hpp"
#include "verification/fcc_elasticity.hpp"
#include "verification/fcc_lattice_case.hpp"
#include "verification/voigt.hpp"
#include "dem/laboratory_test.hpp"
#include "dem/packing.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Case {
  std::string name, quantity;
  double reference = 0.0;
  std::string reference_source;
  double measured = 0.0;
  double tolerance = 0.0;  // relative unless `absolute`
  bool absolute = false;
  bool lower_bound = false;  // pass when measured >= reference (tolerance unused)
  bool upper_bound = false;  // pass when measured <= reference
  bool pass = false;
  double wall_s = 0.0;
};

std::string kind(const Case& c) {
  return c.lower_bound ? "lower_bound" : c.upper_bound ? "upper_bound" : c.absolute ? "absolute" : "relative";
}

class Suite {
public:
  void add(Case c, double wall_s) {
    const double err = c.absolute ? std::abs(c.measured - c.reference)
                                  : std::abs(c.measured - c.reference) / std::max(std::abs(c.reference), 1e-300);
    c.pass = std::isfinite(c.measured) && (c.lower_bound   ? c.measured >= c.reference
                                                : c.upper_bound ? c.measured <= c.reference
                                                                : err <= c.tolerance);
    c.wall_s = wall_s;
    std::cerr << std::left << std::setw(44) << c.name << (c.pass ? " pass " : " FAIL ") << std::setprecision(8)
              << c.measured << " vs " << c.reference << " (" << kind(c) << " " << c.tolerance << ", " << std::setprecision(3) << wall_s << " s)\n";
    cases_.push_back(std::move(c));
  }
  const std::vector<Case>& cases() const { return cases_; }

private:
  std::vector<Case> cases_;
};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void fcc_cases(Suite& suite, const dem::Parameters& p, bool quick) {
  const double alpha = p.contact.ks_kn, eps = -1e-7, r = verification::fcc_case_radius;
  const double kn = dem::pi * p.contact.E_c * 2.0 * r / 4.0;
  const verification::CubicModuli m = verification::fcc_moduli(kn, alpha * kn, r);
  const std::string src = "closed form, FCC of equal spheres (DESIGN.md; verification/fcc_elasticity.hpp)";
  auto t0 = std::chrono::steady_clock::now();
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e(2, 2) = eps;
  const verification::LatticeResult u = verification::strain_lattice(alpha, e, quick ? 30000 : 40000);
  const double t_u = since(t0);
  suite.add({"fcc_lattice_C11", "sigma_zz / eps_zz (Pa)", m.C11, src, u.stress(2, 2) / eps, 1e-6}, t_u);
  suite.add({"fcc_lattice_C12", "sigma_xx / eps_zz (Pa), tolerance on the C11 scale", m.C12, src,
             u.stress(0, 0) / eps, 1e-6 * m.C11, true}, 0.0);
  t0 = std::chrono::steady_clock::now();
  e.setZero();
  e(0, 2) = e(2, 0) = 0.5e-7;
  const verification::LatticeResult s = verification::strain_lattice(alpha, e, quick ? 30000 : 40000);
  suite.add({"fcc_lattice_C44", "sigma_xz / gamma_xz (Pa)", m.C44, src, s.stress(0, 2) / 1e-7, 1e-6}, since(t0));
}

void continuum_cases(Suite& suite, const verification::ContinuumSpecimen& base, bool quick) {
  auto t0 = std::chrono::steady_clock::now();
  const auto fr = verification::rigid_platen_compression(base, verification::PlatenCondition::frictionless);
  const double t_fr = since(t0);
  const std::string exact = "exact: homogeneous uniaxial stress (frictionless rigid platens)";
  suite.add({"continuum_frictionless_platens_E", "apparent modulus (Pa)", base.material.E, exact, fr.E, 1e-9}, t_fr);
  suite.add({"continuum_frictionless_platens_nu", "apparent Poisson's ratio", base.material.nu, exact, fr.nu, 1e-9}, 0.0);

  t0 = std::chrono::steady_clock::now();
  const double p = 10e6;
  const auto hy = verification::hydrostatic_compression(base, p);
  const double K = base.material.E / (3.0 * (1.0 - 2.0 * base.material.nu));
  suite.add({"continuum_hydrostatic_volumetric_strain", "volumetric strain at p = 10 MPa", p / K,
             "Lame: uniform compression, p / K", hy.volumetric_strain, 1e-9}, since(t0));

  // Bonded platens: no closed form; three refinements give the observed order and a Richardson
  // estimate of the discretisation error of the finest, which must be well below the 1% that a
  // DEM-vs-continuum comparison will use.
  t0 = std::chrono::steady_clock::now();
  std::vector<double> E;
  const unsigned first = quick ? 0 : 1;
  for (unsigned k = first; k < first + 3; ++k) {
    verification::ContinuumSpecimen s = base;
    s.refinements = k;
    E.push_back(verification::rigid_platen_compression(s, verification::PlatenCondition::bonded).E);
  }
  const double order = std::log2(std::abs(E[1] - E[0]) / std::abs(E[2] - E[1]));
  const double richardson = (E[2] - E[1]) / (std::pow(2.0, order) - 1.0);
  const double extrapolated = E[2] + richardson;
  const double t_b = since(t0);
  Case c{"continuum_bonded_platens_discretisation_error", "Richardson error estimate of the finest apparent E (relative)",
         0.0, "mesh convergence (3 refinements, observed order " + std::to_string(order) + ")",
         std::abs(richardson / extrapolated), 1e-2, true};
  suite.add(c, t_b);
  Case restraint{"continuum_bonded_platens_end_restraint", "apparent E / E (end restraint stiffens)", 1.0,
                 "frictionless value: a lower bound", extrapolated / base.material.E, 0.0};
  restraint.lower_bound = true;
  suite.add(restraint, 0.0);
}

// The random packing against the Voigt estimate of its own bond fabric (an upper bound on E).
void voigt_cases(Suite& suite, dem::Parameters p) {
  const auto t0 = std::chrono::steady_clock::now();
  const dem::Particles s = dem::make_specimen(p);
  auto sim = dem::make_bonded_simulation(s, p);
  const dem::ContactList& c = sim->contacts();
  std::vector<Eigen::Vector3d> n;
  std::vector<double> l, kn, ks;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] != dem::BondState::bonded) continue;
    const Eigen::Vector3d d = s.position[c.b[k]] - s.position[c.a[k]];
    n.push_back(d.normalized());
    l.push_back(d.norm());
    kn.push_back(c.kn[k]);
    ks.push_back(c.ks[k]);
  }
  const double volume = dem::pi * 0.25 * p.specimen.diameter * p.specimen.diameter * p.specimen.height;
  const verification::IsotropicEstimate v = verification::voigt_estimate(n, l, kn, ks, volume);
  p.test.type = dem::TestKind::uniaxial;
  p.test.max_strain = 5e-4;  // elastic: no bond breaks before ~1.5e-3
  const dem::TestResult r = dem::run_laboratory_test(*sim, p);
  Case e{"random_packing_E_below_voigt", "E (Pa), tangent, frictionless rigid platens, strain to 5e-4", v.E_z,
         "Voigt (uniform strain) estimate of the packing's own bond fabric, E along the axis: an upper bound",
         r.macro.E_tangent, 0.0};
  e.upper_bound = true;
  suite.add(e, since(t0));
  std::cerr << "  (random packing: DEM E " << r.macro.E_tangent * 1e-9 << " GPa, nu " << r.macro.nu << "; Voigt E "
            << v.E_z * 1e-9 << " GPa along the axis (isotropic part " << v.E * 1e-9 << "), nu_zx " << v.nu_zx << ")\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"verify: verification suites of rockdem (Wang & Tonon 2009 bonded-sphere DEM)"};
  std::string suite_name = "elastic", out = "verify-out";
  std::vector<std::string> overrides;
  bool quick = false;
  int threads = 0;
  app.add_option("--suite", suite_name, "suite to run")->check(CLI::IsMember({"elastic"}));
  app.add_flag("--quick", quick, "lower fidelity (CI)");
  app.add_option("--set", overrides, "override an input key: section.key=value (repeatable)");
  app.add_option("--out,-o", out, "output directory")->capture_default_str();
  app.add_option("--threads", threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  CLI11_PARSE(app, argc, argv);
  try {
    const dem::Parameters p = dem::read_parameters("", overrides);
    if (threads > 0) omp_set_num_threads(threads);
    const auto t0 = std::chrono::steady_clock::now();
    Suite suite;
    fcc_cases(suite, p, quick);
    voigt_cases(suite, p);
    verification::ContinuumSpecimen spec;
    spec.radius = 0.5 * p.specimen.diameter;
    spec.height = p.specimen.height;
    spec.material = {69e9, 0.26};  // Lac du Bonnet (Table 1) until the DEM's own E, nu feed these cases
    continuum_cases(suite, spec, quick);

    fs::create_directories(out);
    json cases = json::array();
    int failed = 0;
    for (const Case& c : suite.cases()) {
      failed += !c.pass;
      cases.push_back({{"name", c.name}, {"quantity", c.quantity}, {"reference", c.reference},
                       {"reference_source", c.reference_source}, {"measured", c.measured},
                       {"tolerance", c.tolerance}, {"tolerance_kind", kind(c)},
                       {"pass", c.pass}, {"wall_s", c.wall_s}});
    }
    json report = {{"suite", suite_name}, {"quick", quick}, {"cases", cases}, {"n_failed", failed},
                   {"wall_s", since(t0)}, {"inputs", json::parse(dem::parameters_as_json(p))},
                   {"continuum_material", {{"E_GPa", spec.material.E * 1e-9}, {"nu", spec.material.nu}}}};
    std::ofstream(fs::path(out) / "report.json") << std::setw(2) << report << "\n";
    std::ofstream md(fs::path(out) / "report.md");
    md << "# verify --suite " << suite_name << (quick ? " --quick" : "") << "\n\n"
       << suite.cases().size() - failed << " of " << suite.cases().size() << " cases pass ("
       << std::setprecision(3) << since(t0) << " s).\n\n| case | quantity | reference | measured | tolerance | pass | source |\n|---|---|---|---|---|---|---|\n";
    for (const Case& c : suite.cases())
      md << "| " << c.name << " | " << c.quantity << " | " << std::setprecision(9) << c.reference << " | " << c.measured
         << " | " << c.tolerance << " (" << kind(c) << ") | " << (c.pass ? "yes" : "**no**") << " | "
         << c.reference_source << " |\n";
    std::cout << suite.cases().size() - failed << " of " << suite.cases().size() << " cases pass; wrote "
              << (fs::path(out) / "report.json").string() << "\n";
    return failed == 0 ? 0 : 1;
  } catch (const dem::InputError& e) {
    std::cerr << "verify: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "verify: " << e.what() << "\n";
    return 1;
  }
}

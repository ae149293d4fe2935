// Case 3: continuum FEM references of the 16 x 32 mm cylinder (deal.II, fem/), with the DEM's own
// frictionless-platen E and nu (mean over the seeds) as the material, and the DEM with the same
// boundary conditions against them:
//   frictionless rigid platens and lateral pressure: exact (homogeneous) solutions;
//   bonded rigid platens, bonded and frictionless steel platens: no closed form; three refinements give the
//     observed order and a Richardson estimate of the discretisation error, which must stay well
//     below the packing scatter the DEM comparison uses;
//   DEM glued rigid platens vs continuum bonded (material: the DEM with bilateral platens, the same
//     end contacts without shear); DEM FEM steel platens (glued) vs continuum bonded
//     steel platens; DEM FEM steel platens (frictionless) vs the continuum contact solution
//     (separate bodies tied axially; the series estimate reported beside it); DEM Coulomb
//     platens (mu 0.3) between the frictionless and bonded continua.
// The tolerance of a DEM-vs-continuum case is the packing scatter: twice the sample standard
// deviation of the frictionless E (or nu) over the seeds, at least 2% (0.01 for nu).
#include "suite.hpp"

#include "fem/axisymmetric_cylinder.hpp"
#include "verification/continuum_cases.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace verify {

namespace {

struct Converged {
  double value = 0.0, order = 0.0, richardson = 0.0;  // extrapolated value, observed order, error estimate of the finest
};

template <class F>
Converged converge(F apparent_E, unsigned first) {
  double E[3];
  for (unsigned k = 0; k < 3; ++k) E[k] = apparent_E(first + k);
  Converged c;
  c.order = std::log2(std::abs(E[1] - E[0]) / std::abs(E[2] - E[1]));
  c.richardson = (E[2] - E[1]) / (std::pow(2.0, c.order) - 1.0);
  c.value = E[2] + c.richardson;
  return c;
}

struct DemApparent {
  double E = 0.0, nu = 0.0, wall_s = 0.0;
};

// The seed mean of the DEM's apparent E and nu with the given platens (--quick: the first seed).
DemApparent dem_apparent(const Context& ctx, const std::function<void(dem::Parameters&)>& platens) {
  DemApparent a;
  const std::size_t n = ctx.quick ? 1 : ctx.specimens.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Specimen& s = ctx.specimens[k];
    dem::Parameters p = ctx.p;
    p.specimen.seed = s.seed;
    platens(p);
    const verification::ElasticProbeResult r = verification::elastic_compression(s.packing, p, ctx.deformable_platens);
    a.E += r.platen.E / static_cast<double>(n);
    a.nu += r.platen.nu / static_cast<double>(n);
    a.wall_s += r.wall_s;
  }
  return a;
}

}  // namespace

void continuum_cases(Suite& suite, Context& ctx) {
  verification::ContinuumSpecimen base;
  base.radius = 0.5 * ctx.p.specimen.diameter;
  base.height = ctx.p.specimen.height;
  base.material = {ctx.E_mean(), ctx.nu_mean()};
  const double tol_E = ctx.tolerance_E(), tol_nu = ctx.tolerance_nu();
  const std::string scatter = " (tolerance: packing scatter over " + std::to_string(ctx.specimens.size()) + " seeds)";
  std::cerr << "  continuum material = DEM frictionless mean: E " << base.material.E * 1e-9 << " GPa (sd "
            << ctx.E_std() * 1e-9 << "), nu " << base.material.nu << " (sd " << ctx.nu_std() << "); tolerances "
            << tol_E << " on E, " << tol_nu << " on nu" << std::endl;

  auto t0 = std::chrono::steady_clock::now();
  const auto fr = verification::rigid_platen_compression(base, verification::PlatenCondition::frictionless);
  const std::string exact = "exact: homogeneous uniaxial stress (frictionless rigid platens)";
  suite.add({"continuum_frictionless_platens_E", "apparent modulus (Pa)", base.material.E, exact, fr.E, 1e-9}, since(t0));
  suite.add({"continuum_frictionless_platens_nu", "apparent Poisson's ratio", base.material.nu, exact, fr.nu, 1e-9});
  t0 = std::chrono::steady_clock::now();
  const double p = 10e6;
  const auto hy = verification::hydrostatic_compression(base, p);
  const double K = base.material.E / (3.0 * (1.0 - 2.0 * base.material.nu));
  suite.add({"continuum_hydrostatic_volumetric_strain", "volumetric strain at p = 10 MPa", p / K,
             "Lame: uniform compression, p / K", hy.volumetric_strain, 1e-9}, since(t0));

  // The continuum of the glued comparisons: the DEM with bilateral platens (normal springs on every
  // end sphere from the start, no shear) is the frictionless rigid platen with the same contact set
  // as glued platens; sliding platens at first touch only the lowest spheres, and the seating of
  // the rough ends is a compliance of the DEM's interface layer that no continuum has.
  t0 = std::chrono::steady_clock::now();
  const DemApparent bilateral = dem_apparent(ctx, [](dem::Parameters& q) { q.platens.interface = dem::PlatenParameters::Interface::bilateral; });
  verification::ContinuumSpecimen held = base;
  held.material = {bilateral.E, bilateral.nu};
  std::cerr << "  continuum material of the glued comparisons = DEM bilateral platens: E " << bilateral.E * 1e-9
            << " GPa, nu " << bilateral.nu << " (" << since(t0) << " s)" << std::endl;
  const unsigned first = ctx.quick ? 0 : 1;
  t0 = std::chrono::steady_clock::now();
  const Converged bonded = converge([&](unsigned k) {
    verification::ContinuumSpecimen s = held;
    s.refinements = k;
    return verification::rigid_platen_compression(s, verification::PlatenCondition::bonded).E;
  }, first);
  verification::ContinuumSpecimen fine = held;
  fine.refinements = first + 2;
  const auto bonded_fine = verification::rigid_platen_compression(fine, verification::PlatenCondition::bonded);
  suite.add({"continuum_bonded_platens_discretisation_error", "Richardson error estimate of the finest apparent E (relative)",
             0.0, "mesh convergence (3 refinements, observed order " + std::to_string(bonded.order) + ")",
             std::abs(bonded.richardson / bonded.value), 0.25 * tol_E, Judge::absolute}, since(t0));
  suite.add({"continuum_bonded_platens_end_restraint", "apparent E / E (end restraint stiffens)", 1.0,
             "frictionless value: a lower bound", bonded.value / held.material.E, 0.0, Judge::lower_bound});
  // The same problem solved independently (issue 10, item 10): axisymmetric (r, z) elements on
  // meshes graded at the platen edges (fem/axisymmetric_cylinder: 3 levels, 2 to 5 extra edge
  // refinements), whose own Richardson estimate is orders smaller. The 3D extrapolated value must
  // agree with it within the 3D Richardson estimate plus the axisymmetric one; the true error of
  // the finest 3D mesh is reported beside its estimate.
  t0 = std::chrono::steady_clock::now();
  const Converged axisymmetric = converge([&](unsigned k) {
    fem::AxisymmetricCylinderProblem a;
    a.radius = held.radius;
    a.height = held.height;
    a.E = held.material.E;
    a.nu = held.material.nu;
    a.global_refinements = 3 + k;
    a.edge_refinements = 3 + k;
    return fem::solve_axisymmetric_cylinder(a).apparent_modulus;
  }, 0);
  const double tol_axi = std::abs(bonded.richardson / bonded.value) + std::abs(axisymmetric.richardson / axisymmetric.value);
  suite.add({"continuum_bonded_platens_E_axisymmetric_check",
             "3D Richardson-extrapolated apparent E (Pa) against the axisymmetric solution", axisymmetric.value,
             "deal.II axisymmetric (r, z), graded at the platen edges, Richardson over 3 levels (order " +
                 std::to_string(axisymmetric.order) + "); tolerance: both Richardson estimates",
             bonded.value, tol_axi}, since(t0));
  suite.add({"continuum_bonded_platens_true_error_of_finest_3d", "|E_3D finest - E_axisymmetric| / E_axisymmetric",
             std::abs(bonded.richardson / bonded.value),
             "reference column: the 3D Richardson estimate of the same error", std::abs(bonded_fine.E / axisymmetric.value - 1.0),
             0.0, Judge::info});

  const verification::SteelPlatens steel{{ctx.p.platens.E, ctx.p.platens.nu}, ctx.p.platens.thickness};
  t0 = std::chrono::steady_clock::now();
  const Converged steel_bonded = converge([&](unsigned k) {
    verification::ContinuumSpecimen s = held;
    s.refinements = k;
    return verification::steel_platen_compression(s, steel, verification::PlatenInterface::bonded).E;
  }, 0);
  verification::ContinuumSpecimen steel_fine = held;
  steel_fine.refinements = 2;
  const auto steel_bonded_fine = verification::steel_platen_compression(steel_fine, steel, verification::PlatenInterface::bonded);
  suite.add({"continuum_steel_platens_discretisation_error", "Richardson error estimate of the finest apparent E (relative)",
             0.0, "mesh convergence (3 refinements, observed order " + std::to_string(steel_bonded.order) + ")",
             std::abs(steel_bonded.richardson / steel_bonded.value), 0.25 * tol_E, Judge::absolute}, since(t0));
  // Frictionless steel platens: the DEM's sliding-platen material between separate FE platens,
  // tied axially only (the contact solution), and the series estimate beside it.
  t0 = std::chrono::steady_clock::now();
  const Converged steel_free = converge([&](unsigned k) {
    verification::ContinuumSpecimen s = base;
    s.refinements = k;
    return verification::steel_platen_compression(s, steel, verification::PlatenInterface::frictionless).E;
  }, 0);
  verification::ContinuumSpecimen free_fine = base;
  free_fine.refinements = 2;
  const auto steel_free_fine = verification::steel_platen_compression(free_fine, steel, verification::PlatenInterface::frictionless);
  const auto steel_series = verification::steel_platen_compression(free_fine, steel, verification::PlatenInterface::frictionless_series);
  suite.add({"continuum_steel_frictionless_discretisation_error", "Richardson error estimate of the finest apparent E (relative)",
             0.0, "mesh convergence (3 refinements, observed order " + std::to_string(steel_free.order) + ")",
             std::abs(steel_free.richardson / steel_free.value), 0.25 * tol_E, Judge::absolute}, since(t0));
  suite.add({"continuum_steel_frictionless_interface_compressive", "least interface pressure / mean (finest mesh)", 0.0,
             "a frictionless contact cannot pull: the axial tie holds only if the pressure stays positive",
             steel_free_fine.interface_pressure_min / steel_free_fine.interface_pressure_mean, 0.0, Judge::lower_bound});
  suite.add({"continuum_steel_frictionless_series_estimate", "apparent E (Pa), series estimate (uniform stress, finest mesh)",
             steel_free_fine.E, "continuum contact solution, same mesh", steel_series.E, 0.0, Judge::info});

  // The DEM with the same boundary conditions.
  t0 = std::chrono::steady_clock::now();
  const DemApparent glued = dem_apparent(ctx, [](dem::Parameters& q) { q.platens.interface = dem::PlatenParameters::Interface::glued; });
  suite.add({"dem_vs_continuum_bonded_rigid_platens_E", "apparent E (Pa), DEM glued rigid platens (seed mean)", bonded.value,
             "continuum, bonded rigid platens (Richardson-extrapolated)" + scatter, glued.E, tol_E}, since(t0));
  // nu does not follow the continuum here: glued end spheres still roll (the contact law has no
  // rolling resistance) and their shear glue is K_s/K_n times the normal spring, so the DEM's
  // "bonded" ends restrain the lateral expansion far less than a no-slip continuum face. What
  // holds is the bound: restraint can only lower the hull-mean nu below the bilateral value.
  suite.add({"dem_bonded_rigid_platens_nu_below_bilateral", "apparent nu, DEM glued rigid platens, boundary mean radial strain",
             bilateral.nu + tol_nu, "DEM bilateral platens plus the scatter: end restraint can only lower nu", glued.nu, 0.0,
             Judge::upper_bound});
  suite.add({"dem_vs_continuum_bonded_rigid_platens_nu", "apparent nu, DEM glued rigid platens (reported: see the source)",
             bonded_fine.nu_hull_mean, "continuum bonded rigid platens, hull-mean; the DEM's glued ends roll, the continuum's cannot",
             glued.nu, 0.0, Judge::info});
  t0 = std::chrono::steady_clock::now();
  const DemApparent coulomb = dem_apparent(ctx, [](dem::Parameters& q) { q.platens.friction = 0.3; });
  suite.add({"dem_coulomb_platens_E_above_frictionless", "apparent E (Pa), DEM platens mu 0.3 (seed mean)",
             ctx.E_mean() * (1.0 - tol_E), "frictionless continuum less the scatter: friction can only restrain",
             coulomb.E, 0.0, Judge::lower_bound}, since(t0));
  suite.add({"dem_coulomb_platens_E_below_bonded", "apparent E (Pa), DEM platens mu 0.3 (seed mean)",
             bonded.value * (1.0 + tol_E), "bonded continuum (bilateral DEM material) plus the scatter: nothing restrains more",
             coulomb.E, 0.0, Judge::upper_bound});
  t0 = std::chrono::steady_clock::now();
  const DemApparent fem_glued = dem_apparent(ctx, [](dem::Parameters& q) {
    q.platens.type = dem::PlatenKind::fem;
    q.platens.interface = dem::PlatenParameters::Interface::glued;
  });
  suite.add({"dem_vs_continuum_steel_platens_bonded_E", "apparent E (Pa, ram strain), DEM FEM steel platens glued",
             steel_bonded.value, "continuum, specimen bonded to steel platens (Richardson-extrapolated)" + scatter,
             fem_glued.E, tol_E}, since(t0));
  suite.add({"dem_vs_continuum_steel_platens_bonded_nu", "apparent nu, boundary mean radial strain", steel_bonded_fine.nu_hull_mean,
             "continuum, bonded steel platens, hull-mean radial strain" + scatter, fem_glued.nu, tol_nu, Judge::absolute});
  t0 = std::chrono::steady_clock::now();
  const DemApparent fem_free = dem_apparent(ctx, [](dem::Parameters& q) { q.platens.type = dem::PlatenKind::fem; });
  suite.add({"dem_vs_continuum_steel_platens_frictionless_E", "apparent E (Pa, ram strain), DEM FEM steel platens frictionless",
             steel_free.value, "continuum, specimen sliding on steel platens (contact solution, Richardson-extrapolated)" + scatter,
             fem_free.E, tol_E}, since(t0));
  suite.add({"dem_vs_continuum_steel_platens_frictionless_nu", "apparent nu (ram strain), boundary mean radial strain",
             steel_free_fine.nu_hull_mean, "continuum, frictionless steel platens, hull-mean radial strain" + scatter, fem_free.nu,
             tol_nu, Judge::absolute});

  ctx.data["continuum"] = {
      {"material_sliding", {{"E_GPa", base.material.E * 1e-9}, {"nu", base.material.nu}}},
      {"material_bilateral", {{"E_GPa", held.material.E * 1e-9}, {"nu", held.material.nu}}},
      {"tolerance_E_relative", tol_E}, {"tolerance_nu_absolute", tol_nu},
      {"rows", {{{"condition", "rigid frictionless"}, {"continuum_E_GPa", base.material.E * 1e-9}, {"continuum_nu", base.material.nu},
                 {"dem_E_GPa", ctx.E_mean() * 1e-9}, {"dem_nu", ctx.nu_mean()}},
                {{"condition", "rigid bilateral (frictionless, no gaps)"}, {"continuum_E_GPa", held.material.E * 1e-9},
                 {"continuum_nu", held.material.nu}, {"dem_E_GPa", bilateral.E * 1e-9}, {"dem_nu", bilateral.nu}},
                {{"condition", "rigid bonded / glued"}, {"continuum_E_GPa", bonded.value * 1e-9}, {"continuum_nu", bonded_fine.nu_hull_mean},
                 {"dem_E_GPa", glued.E * 1e-9}, {"dem_nu", glued.nu}},
                {{"condition", "rigid Coulomb mu 0.3"}, {"continuum_E_GPa", nullptr}, {"continuum_nu", nullptr},
                 {"dem_E_GPa", coulomb.E * 1e-9}, {"dem_nu", coulomb.nu}},
                {{"condition", "steel FEM bonded / glued"}, {"continuum_E_GPa", steel_bonded.value * 1e-9},
                 {"continuum_nu", steel_bonded_fine.nu_hull_mean}, {"dem_E_GPa", fem_glued.E * 1e-9}, {"dem_nu", fem_glued.nu}},
                {{"condition", "steel FEM frictionless"}, {"continuum_E_GPa", steel_free.value * 1e-9},
                 {"continuum_nu", steel_free_fine.nu_hull_mean}, {"dem_E_GPa", fem_free.E * 1e-9}, {"dem_nu", fem_free.nu}}}},
      {"steel_frictionless_series_E_GPa", steel_series.E * 1e-9},
      {"steel_frictionless_interface_pressure_min_over_mean",
       steel_free_fine.interface_pressure_min / steel_free_fine.interface_pressure_mean}};
  verification::Plot plot{"Apparent E: DEM (seed mean) against the continuum", "case", "apparent E (GPa)", {}};
  verification::PlotSeries cont{"continuum", {0, 1, 3, 4}, {base.material.E * 1e-9, bonded.value * 1e-9,
                                steel_bonded.value * 1e-9, steel_free.value * 1e-9}};
  cont.markers = true;
  verification::PlotSeries demp{"DEM", {0, 1, 2, 3, 4}, {ctx.E_mean() * 1e-9, glued.E * 1e-9, coulomb.E * 1e-9,
                                fem_glued.E * 1e-9, fem_free.E * 1e-9}};
  demp.markers = true;
  plot.series = {cont, demp};
  plot.x_label = "0 rigid frictionless, 1 rigid bonded, 2 rigid mu 0.3, 3 steel bonded, 4 steel frictionless";
  ctx.plots.push_back({"dem_vs_continuum", plot});
  verification::Plot bulge{"Continuum radial bulge: u_r / (r eps_axial) along the specimen", "z (mm)",
                           "u_r / (r eps_axial)", {}};
  for (const auto& [label, response] : {std::pair<std::string, const verification::ApparentResponse*>{"rigid bonded", &bonded_fine},
                                        {"steel bonded", &steel_bonded_fine},
                                        {"steel frictionless", &steel_free_fine}}) {
    verification::PlotSeries series{label, {}, {}};
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& [z, f] : response->bulge) {
      series.x.push_back(z * 1e3);
      series.y.push_back(f);
      rows.push_back({z * 1e3, f});
    }
    bulge.series.push_back(series);
    std::string key = label;
    std::replace(key.begin(), key.end(), ' ', '_');
    ctx.data["continuum"]["bulge_" + key + "_z_mm_vs_ur_over_r_eps"] = rows;
  }
  ctx.plots.push_back({"continuum_bulge", bulge});
}

}  // namespace verify

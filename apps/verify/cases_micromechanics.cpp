// Case 2: the random packing against micromechanics of its own bond fabric. The Voigt (uniform
// strain) estimate is a rigorous upper bound on E (checked here at the input K_s/K_n and over the
// K_s/K_n sweep in the Liao group); the static (uniform stress) estimate is reported beside it, as
// are the moduli from the three strain measures (platens, particle best fit, contact best fit).
#include "suite.hpp"

#include "verification/micromechanics.hpp"

#include <iostream>

namespace verify {

void micromechanics_cases(Suite& suite, Context& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  const Specimen& s = ctx.specimens.front();
  const verification::BondFabric& f = s.fabric;
  const verification::IsotropicEstimate v = verification::voigt_estimate(f.normals, f.lengths, f.kn, f.ks, f.volume);
  const verification::IsotropicEstimate st = verification::static_estimate(f.normals, f.lengths, f.kn, f.ks, f.volume);
  const verification::ElasticProbeResult& r = s.frictionless;
  const double t_fabric = since(t0) + r.wall_s;
  suite.add({"random_packing_E_below_voigt", "E (Pa), frictionless rigid platens, platen strain, equilibrium", v.E_z,
             "Voigt (uniform strain) estimate of the packing's own bonds, E along the axis: an upper bound",
             r.platen.E, 0.0, Judge::upper_bound}, t_fabric);
  suite.add({"random_packing_E_static_estimate", "static (uniform stress) estimate of E_z (Pa); DEM E beside it",
             st.E_z, "Liao et al. 1997 static hypothesis on the packing's bonds (not a bound)", r.platen.E, 0.0, Judge::info});
  suite.add({"random_packing_nu_voigt", "Voigt nu_zx; DEM nu (platen strain) beside it", v.nu_zx,
             "Voigt estimate: nu <= 0.25 for any fabric; non-affine relaxation raises the DEM's", r.platen.nu, 0.0,
             Judge::info});
  suite.add({"random_packing_nu_static_estimate", "static estimate nu_zx; DEM nu beside it", st.nu_zx,
             "Liao et al. 1997 static hypothesis (not a bound)", r.platen.nu, 0.0, Judge::info});
  const struct {
    const char* name;
    const verification::StrainMeasure& m;
  } measures[] = {{"particle_fit", r.particle_fit}, {"contact_fit", r.contact_fit}};
  for (const auto& [name, m] : measures) {
    suite.add({std::string("random_packing_E_") + name, std::string("E (Pa) from the ") + name +
               " strain of the central sub-volume; platen-strain E as the reference", r.platen.E,
               "same test, platen strain", m.E, 0.0, Judge::info});
    suite.add({std::string("random_packing_nu_") + name, std::string("nu from the ") + name + " strain",
               r.platen.nu, "same test, boundary spheres' radial strain", m.nu, 0.0, Judge::info});
  }
  // Issue 10: the boundary spheres' radial strain, each over its own radial position, must read
  // the lateral strain of the interior (the particle best fit of the central sub-volume) within the
  // packing scatter; divided by R (centres sit at ~0.85 R) it read ~0.82 of it.
  suite.add({"random_packing_nu_boundary_vs_particle_fit", "nu, boundary spheres' radial strain",
             r.particle_fit.nu, "same test, particle best fit of the central sub-volume; tolerance: packing scatter",
             r.platen.nu, ctx.tolerance_nu(), Judge::absolute});
  suite.add({"random_packing_E_gauge", "E (Pa), internal axial gauge over the central half; platen E as the reference",
             r.platen.E, "same test, platen strain", r.gauge.E, 0.0, Judge::info});
  suite.add({"random_packing_nu_gauge", "nu, boundary spheres between the gauge planes over the gauge strain",
             r.platen.nu, "same test, boundary spheres' radial strain over the platen strain", r.gauge.nu, 0.0, Judge::info});
  std::cerr << "  (fabric: " << f.normals.size() << " bonds; Voigt E_z " << v.E_z * 1e-9 << " GPa, nu_zx " << v.nu_zx
            << "; static E_z " << st.E_z * 1e-9 << " GPa, nu_zx " << st.nu_zx << "; DEM " << r.platen.E * 1e-9
            << " GPa, nu " << r.platen.nu << "; particle fit " << r.particle_fit.E * 1e-9 << " GPa / "
            << r.particle_fit.nu << " over " << r.n_fit_particles << " spheres; contact fit " << r.contact_fit.E * 1e-9
            << " GPa / " << r.contact_fit.nu << " over " << r.n_fit_contacts << " bonds)" << std::endl;

  nlohmann::json& d = ctx.data["micromechanics"];
  d = {{"n_bonds", f.normals.size()},
       {"voigt", {{"E_z_GPa", v.E_z * 1e-9}, {"nu_zx", v.nu_zx}, {"E_iso_GPa", v.E * 1e-9}, {"K_iso_GPa", v.K * 1e-9}, {"nu_iso", v.nu}}},
       {"static", {{"E_z_GPa", st.E_z * 1e-9}, {"nu_zx", st.nu_zx}, {"E_iso_GPa", st.E * 1e-9}, {"K_iso_GPa", st.K * 1e-9}, {"nu_iso", st.nu}}},
       {"dem", {{"platen", {{"E_GPa", r.platen.E * 1e-9}, {"nu", r.platen.nu}}},
                {"particle_fit", {{"E_GPa", r.particle_fit.E * 1e-9}, {"nu", r.particle_fit.nu}, {"n_particles", r.n_fit_particles}}},
                {"contact_fit", {{"E_GPa", r.contact_fit.E * 1e-9}, {"nu", r.contact_fit.nu}, {"n_bonds", r.n_fit_contacts}}},
                {"gauge", {{"E_GPa", r.gauge.E * 1e-9}, {"nu", r.gauge.nu}}},
                {"axial_stress_MPa", r.axial_stress * 1e-6}, {"unbalanced_force_ratio", r.unbalanced_force_ratio}}}};
  verification::Plot plot{"Frictionless rigid platens: loading to equilibrium", "axial strain (platens)", "axial stress (MPa)", {}};
  for (const Specimen& sp : ctx.specimens) {
    verification::PlotSeries series{"seed " + std::to_string(sp.seed), sp.frictionless.curve_strain, {}};
    for (const double x : sp.frictionless.curve_stress) series.y.push_back(x * 1e-6);
    plot.series.push_back(series);
  }
  verification::PlotSeries voigt{"Voigt bound", {0.0, r.platen.axial}, {0.0, v.E_z * r.platen.axial * 1e-6}};
  voigt.dashed = true;
  plot.series.push_back(voigt);
  verification::PlotSeries stat{"static est.", {0.0, r.platen.axial}, {0.0, st.E_z * r.platen.axial * 1e-6}};
  stat.dashed = true;
  plot.series.push_back(stat);
  ctx.plots.push_back({"stress_strain_frictionless", plot});
}

}  // namespace verify

// Case 6, reported without pass/fail: the particle-size dependence of E and nu (Sec. 4.5, Fig. 14a:
// mean radii 0.44 to 1.13 mm, in the same 16 x 32 mm cylinder), one packing per size at one porosity, frictionless
// rigid platens; the packing-to-packing scatter at the input size comes from the seeds of the
// suite. Not run with --quick (the finest specimen, 10^4 spheres, alone takes minutes).
#include "suite.hpp"

#include "dem/packing.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace verify {

void size_cases(Suite& suite, Context& ctx) {
  suite.add({"packing_scatter_E", "sample standard deviation of E over the seeds (Pa)", ctx.E_mean(),
             "mean E of " + std::to_string(ctx.specimens.size()) + " seeds (reference column)", ctx.E_std(), 0.0, Judge::info});
  suite.add({"packing_scatter_nu", "sample standard deviation of nu over the seeds", ctx.nu_mean(),
             "mean nu of the seeds (reference column)", ctx.nu_std(), 0.0, Judge::info});
  if (ctx.quick) return;
  // N for mean radii of about 1.13, 0.95, 0.70 (the default), 0.56 and 0.44 mm: the five of Fig. 14a.
  // Sec. 4.5 varies the particle size "while keeping all other micro parameters fixed", so every
  // size is packed at one porosity: the input's, raised in steps of 0.01 until every size reaches
  // equilibrium with overlaps below the bound (fewer, larger spheres need a looser packing: more of
  // the cylinder is wall layer). The bond coordination (bonds per sphere at lambda) that the
  // porosity leaves each size with is reported beside E and nu, since it is the other candidate
  // cause of a size effect.
  const double n0 = ctx.p.specimen.particles;
  const std::vector<double> radius_factor = {1.64, 1.36, 1.0, 0.80, 0.63};
  dem::Parameters p = ctx.p;
  std::vector<dem::Particles> packings(radius_factor.size());
  std::vector<double> pack_s(radius_factor.size(), 0.0);
  for (std::size_t size = 0; size < radius_factor.size();) {
    const double k = radius_factor[size];
    const auto t0 = std::chrono::steady_clock::now();
    p.specimen.particles = static_cast<int>(std::lround(n0 / (k * k * k)));
    try {
      packings[size] = k == 1.0 && p.specimen.porosity == ctx.p.specimen.porosity ? ctx.specimens.front().packing
                                                                                  : dem::make_specimen(p);
      pack_s[size] = since(t0);
      ++size;
    } catch (const std::runtime_error& e) {
      if (p.specimen.porosity + 0.01 > 0.70) throw;
      p.specimen.porosity += 0.01;
      std::cerr << "  size study: " << p.specimen.particles << " spheres reach no equilibrium with small overlaps at porosity "
                << p.specimen.porosity - 0.01 << "; every size again at " << p.specimen.porosity << std::endl;
      size = 0;  // the porosity is held across sizes: the sizes already packed are packed again
    }
  }
  const double porosity = p.specimen.porosity;
  nlohmann::json rows = nlohmann::json::array();
  verification::PlotSeries e_series{"DEM E", {}, {}};
  e_series.markers = true;
  std::vector<verification::ElasticProbeResult> probes;
  std::vector<double> mean_radius, coordination;
  for (std::size_t size = 0; size < radius_factor.size(); ++size) {
    const auto t0 = std::chrono::steady_clock::now();
    const dem::Particles& packing = packings[size];
    const bool reuse = radius_factor[size] == 1.0 && porosity == ctx.p.specimen.porosity;
    probes.push_back(reuse ? ctx.specimens.front().frictionless : verification::elastic_compression(packing, ctx.p, ctx.deformable_platens));
    double mean_r = 0.0;
    for (const double x : packing.radius) mean_r += x / static_cast<double>(packing.size());
    mean_radius.push_back(mean_r);
    coordination.push_back(2.0 * static_cast<double>(verification::bond_fabric(packing, ctx.p).lengths.size()) /
                           static_cast<double>(packing.size()));
    const verification::ElasticProbeResult& r = probes.back();
    pack_s[size] += since(t0);  // packing and probe of this size
    rows.push_back({{"n_particles", packing.size()}, {"mean_radius_mm", mean_r * 1e3}, {"porosity", porosity},
                    {"bond_coordination", coordination.back()}, {"E_GPa", r.platen.E * 1e-9}, {"nu", r.platen.nu},
                    {"E_particle_fit_GPa", r.particle_fit.E * 1e-9}, {"nu_particle_fit", r.particle_fit.nu},
                    {"wall_s", pack_s[size]}});
    e_series.x.push_back(mean_r * 1e3);
    e_series.y.push_back(r.platen.E * 1e-9);
  }
  const std::size_t input_size = 2;  // radius factor 1.0
  for (std::size_t size = 0; size < radius_factor.size(); ++size) {
    std::ostringstream name, quantity;
    name << "size_E_mean_radius_" << std::fixed;
    name.precision(2);
    name << mean_radius[size] * 1e3 << "mm";
    quantity << "E (Pa), " << packings[size].size() << " spheres, porosity " << porosity << ", "
             << coordination[size] << " bonds per sphere; nu in the report data";
    suite.add({name.str(), quantity.str(), probes[input_size].platen.E,
               "E of the 0.70 mm size at the same porosity (reference column)", probes[size].platen.E, 0.0, Judge::info},
              pack_s[size]);
  }
  ctx.data["size"] = rows;
  ctx.data["size_porosity"] = porosity;
  // Sec. 4.5: "Young's modulus ... decreases from 75.1 to 65.2 GPa as particle size increases from
  // 0.56 to 1.13 mm"; the ratio compares with the finest-to-coarsest drop here (the E_c differ).
  const double paper_ratio = 65.2 / 75.1;
  suite.add({"size_E_coarsest_over_E_0.56mm", "E at the coarsest size / E at 0.56 mm", paper_ratio,
             "paper Sec. 4.5 / Fig. 14a: 65.2 / 75.1 GPa (1.13 vs 0.56 mm), same porosity", e_series.y.front() / e_series.y[3], 0.0,
             Judge::info});
  verification::PlotSeries paper{"paper (Sec. 4.5 text)", {0.56, 1.13}, {75.1, 65.2}};
  paper.markers = true;
  ctx.plots.push_back({"size_dependence", {"Particle size dependence of E (Fig. 14a)", "mean radius (mm)", "E (GPa)", {e_series, paper}}});
}

}  // namespace verify

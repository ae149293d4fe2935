// Case 6, reported without pass/fail: the particle-size dependence of E and nu (Fig. 14a: mean
// radii 0.44 to 1.13 mm, in the same 16 x 32 mm cylinder), one packing per size, frictionless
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
  // Each size is packed as densely as it goes: from the input porosity up in steps of 0.01 until
  // the packing reaches equilibrium with overlaps below the bound. Fewer, larger spheres need more
  // (more of the cylinder is wall layer); the finer packings are looser than jammed at the input
  // porosity and are brought to rest by the packing's quench.
  const double n0 = ctx.p.specimen.particles;
  const std::vector<double> radius_factor = {1.64, 1.36, 1.0, 0.80, 0.63};
  nlohmann::json rows = nlohmann::json::array();
  verification::PlotSeries e_series{"DEM E", {}, {}};
  e_series.markers = true;
  for (std::size_t size = 0; size < radius_factor.size(); ++size) {
    const double k = radius_factor[size];
    const auto t0 = std::chrono::steady_clock::now();
    dem::Parameters p = ctx.p;
    p.specimen.particles = static_cast<int>(std::lround(n0 / (k * k * k)));
    dem::Particles packing;
    if (k == 1.0) {
      packing = ctx.specimens.front().packing;
    } else {
      for (int attempt = 0;; ++attempt) {
        try {
          packing = dem::make_specimen(p);
          break;
        } catch (const std::runtime_error& e) {
          if (attempt == 6 || p.specimen.porosity + 0.01 > 0.70) throw;
          p.specimen.porosity += 0.01;
          std::cerr << "  size study: " << p.specimen.particles << " spheres reach no equilibrium with small overlaps at porosity " << p.specimen.porosity - 0.01 << "; retrying at "
                    << p.specimen.porosity << std::endl;
        }
      }
    }
    const verification::ElasticProbeResult r =
        k == 1.0 ? ctx.specimens.front().frictionless : verification::elastic_compression(packing, p);
    double mean_r = 0.0;
    for (const double x : packing.radius) mean_r += x / static_cast<double>(packing.size());
    std::ostringstream name;
    name << "size_E_mean_radius_" << std::fixed;
    name.precision(2);
    name << mean_r * 1e3 << "mm";
    suite.add({name.str(), "E (Pa), " + std::to_string(packing.size()) + " spheres; nu in the report data",
               ctx.E_mean(), "E of the input size (seed mean, reference column)", r.platen.E, 0.0, Judge::info}, since(t0));
    rows.push_back({{"n_particles", packing.size()}, {"mean_radius_mm", mean_r * 1e3}, {"porosity", p.specimen.porosity},
                    {"E_GPa", r.platen.E * 1e-9},
                    {"nu", r.platen.nu}, {"wall_s", since(t0)}});
    e_series.x.push_back(mean_r * 1e3);
    e_series.y.push_back(r.platen.E * 1e-9);
  }
  ctx.data["size"] = rows;
  // Sec. 4.2: "Young's modulus ... decreases from 75.1 to 65.2 GPa as particle size increases from
  // 0.56 to 1.13 mm"; the ratio compares with the finest-to-coarsest drop here (the E_c differ).
  const double paper_ratio = 65.2 / 75.1;
  suite.add({"size_E_coarsest_over_E_0.56mm", "E at the coarsest size / E at 0.56 mm", paper_ratio,
             "paper Sec. 4.2 / Fig. 14a: 65.2 / 75.1 GPa (1.13 vs 0.56 mm)", e_series.y.front() / e_series.y[3], 0.0,
             Judge::info});
  verification::PlotSeries paper{"paper (Sec. 4.2 text)", {0.56, 1.13}, {75.1, 65.2}};
  paper.markers = true;
  ctx.plots.push_back({"size_dependence", {"Particle size dependence of E (Fig. 14a)", "mean radius (mm)", "E (GPa)", {e_series, paper}}});
}

}  // namespace verify

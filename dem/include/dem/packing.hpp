// Specimen preparation (Section 2.1).
//
// Random packing by radius expansion: radii from a Gaussian truncated so that r_max / r_min equals
// the input ratio, scaled so the spheres fill the cylinder to the target porosity; spheres shrunk
// and placed at random without overlap; radii grown back to full size in stages while an unbonded,
// low-friction DEM cycles inside rigid frictionless walls; cycling continues until equilibrium:
//   mean unbalanced force / mean contact force < specimen.equilibrium_force_ratio, and
//   largest overlap / smaller radius < specimen.max_overlap_ratio.
// Past 10^4 cycling steps all velocities are zeroed every 5000 steps (a quench): in a packing
// looser than jammed, rattlers between contacts feel no force and local damping cannot stop them.
// Also a regular face-centred-cubic packing of equal spheres for the closed-form checks, and a plain
// CSV packing file so one specimen serves many tests.
#pragma once

#include "dem/parameters.hpp"
#include "dem/particles.hpp"

#include <functional>
#include <string>

namespace dem {

struct PackingReport {
  int stages = 0;
  std::int64_t steps = 0;
  std::int64_t neighbour_rebuilds = 0;  // Verlet-list rebuilds over all stages
  double unbalanced_force_ratio = 0.0;
  double max_overlap_ratio = 0.0;
  double porosity = 0.0;           // 1 - (sphere volume - overlap lenses) / container volume
  double nominal_porosity = 0.0;   // 1 - sphere volume / container volume
  double mean_radius = 0.0;        // m
  double radius_ratio = 0.0;       // realised r_max / r_min
  double mean_coordination = 0.0;  // touching contacts per sphere
  double wall_s = 0.0;
};

using ProgressCallback = std::function<void(const std::string&)>;

// Radii of the truncated Gaussian of Section 2.1, scaled to the container and porosity.
std::vector<double> packing_radii(const SpecimenParameters& spec, std::uint64_t seed);

Particles random_packing(const Parameters& p, PackingReport* report = nullptr,
                         const ProgressCallback& progress = {});

// FCC lattice of n_x x n_y x n_z cubic cells of equal spheres of radius r (cube side 2 sqrt(2) r,
// nearest neighbours touching), cube axes along x, y, z, one corner at the origin.
Particles fcc_block(double radius, int nx, int ny, int nz);
// FCC lattice cut to the specimen cylinder: spheres wholly inside.
Particles fcc_cylinder(const SpecimenParameters& spec);

// Builds the specimen the parameters describe: loads specimen.file, or an FCC or random packing.
Particles make_specimen(const Parameters& p, PackingReport* report = nullptr,
                        const ProgressCallback& progress = {});

// Porosity of the packing in the specimen cylinder, overlap lenses subtracted.
double packing_porosity(const Particles& s, double diameter, double height);

// CSV: '#' header lines (format, units, container), then x_m,y_m,z_m,radius_m, 17 significant
// digits so a saved packing loads back bit for bit.
void save_packing(const std::string& path, const Particles& s, const SpecimenParameters& spec);
Particles load_packing(const std::string& path);

}  // namespace dem

// Measurements on a specimen under test: platen stresses and strains, the lateral strain of the
// boundary particles, and the macro properties read from a stress-strain curve.
#pragma once

#include "dem/simulation.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// Spheres on the lateral surface: centre within one mean diameter of the outermost surface.
std::vector<std::int32_t> lateral_boundary_particles(const Particles& s, double specimen_radius);

// Mean radial displacement of the given spheres from their reference positions over the
// specimen radius (positive = expansion).
double lateral_strain(const Particles& s, const std::vector<std::int32_t>& boundary, double specimen_radius);

struct StressStrainPoint {
  double axial_strain;    // compression positive
  double axial_stress;    // Pa, compression positive
  double lateral_strain;  // expansion positive
};

struct MacroProperties {
  double peak_stress = 0.0;      // Pa
  double strain_at_peak = 0.0;
  double E_tangent = 0.0;        // Pa, least-squares slope over the first rise through 40-60% of the peak
  double E_secant = 0.0;         // Pa, stress / strain at 50% of the peak
  double nu = 0.0;               // d(lateral expansion)/d(axial compression) over the same window
  std::size_t peak_index = 0;
};

MacroProperties macro_properties(const std::vector<StressStrainPoint>& curve);

// Least-squares slope of y against x.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace dem

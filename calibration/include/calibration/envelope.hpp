// The strength objective of Section 4.2 and the failure envelope it compares (Eq. 9).
#pragma once

#include "dem/parameters.hpp"
#include "dem/particles.hpp"
#include "calibration/job_pool.hpp"

#include <functional>
#include <string>
#include <vector>

namespace calibration {

// Eq. 9: f = sqrt(sum_i ((sigma_1exp^i - sigma_1sim^i) / sigma_1exp^i)^2) over the n envelope points.
double envelope_misfit(const std::vector<double>& measured_sigma_1, const std::vector<double>& simulated_sigma_1);

// One test of an envelope at confinement p: its peak sigma_1 (sigma_1 at the peak deviator,
// summary.json peak_axial_stress_MPa) and what else a report needs.
struct EnvelopePoint {
  double confining_pressure = 0.0;  // Pa
  double peak_sigma_1 = 0.0;        // Pa
  double E = 0.0, nu = 0.0;         // platen, least squares over 40-60% of the peak
  double strain_at_peak = 0.0;
  std::int64_t steps = 0;
  double wall_s = 0.0;
  std::string stop_reason;
  double E_gauge = 0.0, nu_gauge = 0.0;  // E and nu from the internal gauges (the same window)
  // The loading curve (platen axial strain, sigma_1 in Pa) of the axial stage, and at the same rows
  // the internal gauge's axial strain and the boundary spheres' lateral strain (expansion
  // positive); not kept in the history.
  std::vector<std::pair<double, double>> curve;
  std::vector<double> gauge_axial_strain, lateral_strain;
};


// A computed failure envelope: one laboratory test (uniaxial at p = 0, triaxial above) per
// confinement on `packing` with parameters `p`. A pure function of (p, packing, pressures): each
// test is an independent job, run `jobs` at a time on threads of one engine thread each (and
// spread over `ranks`), so the result does not depend on `jobs` or the ranks. `progress`
// (optional) is told each test this process finished.
std::vector<EnvelopePoint> computed_envelope(const dem::Parameters& p, const dem::Particles& packing,
                                             const std::vector<double>& pressures, int jobs,
                                             const std::function<void(const EnvelopePoint&)>& progress = {},
                                             const JobRanks& ranks = {});

}  // namespace calibration

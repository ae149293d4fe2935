// The small bonded specimen the integration tests share: 300 spheres in an 8 x 16 mm cylinder.
// The walls of a smaller cylinder loosen the packing: at 0.44 it is just jammed (max overlap ~6%).
#pragma once

#include "dem/laboratory_test.hpp"
#include "dem/measurement.hpp"
#include "dem/packing.hpp"
#include "dem/parameters.hpp"

#include <cmath>
#include <vector>

namespace test_support {

inline dem::Parameters small_specimen() {
  dem::Parameters p;
  p.specimen.particles = 300;
  p.specimen.diameter = 8e-3;
  p.specimen.height = 16e-3;
  p.specimen.porosity = 0.44;
  p.specimen.max_overlap_ratio = 0.08;
  p.output.history_interval = 20;
  return p;
}

// Packed once per test program (only the specimen parameters above shape it).
inline const dem::Particles& small_packing() {
  static const dem::Particles s = dem::random_packing(small_specimen());
  return s;
}

// Least-squares slope of the loading stress (|mean platen stress - p|) against the internal gauge's
// axial strain over the axial-loading rows whose loading stress lies in [lo, hi] (Pa) on the rise
// before the first failure: a modulus at one absolute stress level, comparable between tests whose
// peaks differ.
inline double gauge_modulus_between(const dem::TestResult& r, double lo, double hi) {
  std::vector<double> e, s;
  for (const dem::HistoryRow& row : r.history) {
    if (row.stage != 1) continue;
    const double stress = std::abs(0.5 * (row.stress_top + row.stress_bottom) - row.confining_pressure);
    if (stress > hi) break;
    if (stress >= lo) {
      e.push_back(std::abs(row.gauge_axial_strain));
      s.push_back(stress);
    }
  }
  return dem::least_squares_slope(e, s);
}

}  // namespace test_support

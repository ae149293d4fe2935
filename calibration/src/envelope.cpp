#include "calibration/envelope.hpp"

#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"

#include "calibration/dataset.hpp"
#include "calibration/history.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace calibration {

double envelope_misfit(const std::vector<double>& measured, const std::vector<double>& simulated) {
  if (measured.size() != simulated.size() || measured.empty())
    throw std::invalid_argument("envelope_misfit: measured and simulated envelopes differ in length");
  double sum = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double r = (measured[i] - simulated[i]) / measured[i];  // Eq. 9
    sum += r * r;
  }
  return std::sqrt(sum);
}

namespace {
EnvelopePoint run_point(dem::Parameters p, const dem::Particles& packing, double pressure) {
  p.test.type = compression_kind(pressure);
  p.test.confining_pressure = pressure;
  auto sim = dem::make_bonded_simulation(packing, p);
  const dem::TestResult r = dem::run_laboratory_test(*sim, p);
  EnvelopePoint e;
  e.confining_pressure = pressure;
  e.peak_sigma_1 = r.axial.macro.peak_stress;
  e.E = r.axial.macro.platen.E_average;
  e.nu = r.axial.macro.platen.nu_average;
  e.E_gauge = r.axial.macro.gauge.E_average;
  e.nu_gauge = r.axial.macro.gauge.nu_average;
  e.strain_at_peak = r.axial.macro.strain_at_peak;
  e.steps = r.steps;
  e.wall_s = r.wall_s;
  e.stop_reason = r.stop_reason;
  for (const dem::HistoryRow& row : r.history)
    if (row.stage == 1) {
      e.curve.emplace_back(row.axial_strain, 0.5 * (row.stress_top + row.stress_bottom));
      e.gauge_axial_strain.push_back(row.gauge_axial_strain);
      e.lateral_strain.push_back(row.lateral_strain);
    }
  return e;
}
}  // namespace

std::vector<EnvelopePoint> computed_envelope(const dem::Parameters& p, const dem::Particles& packing,
                                             const std::vector<double>& pressures, int jobs,
                                             const std::function<void(const EnvelopePoint&)>& progress,
                                             const JobRanks& ranks) {
  // The tests at higher confinement run longest (their peaks lie at larger strains): started
  // first, they leave no core idle at the end (longest job first). Results return in input order.
  std::vector<std::size_t> order(pressures.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pressures[a] > pressures[b]; });
  const std::vector<EnvelopePoint> by_length = run_jobs<EnvelopePoint>(
      pressures.size(), jobs, ranks, [&](std::size_t i) { return run_point(p, packing, pressures[order[i]]); },
      point_to_json, point_from_json, progress);
  std::vector<EnvelopePoint> points(pressures.size());
  for (std::size_t i = 0; i < order.size(); ++i) points[order[i]] = by_length[i];
  return points;
}

}  // namespace calibration

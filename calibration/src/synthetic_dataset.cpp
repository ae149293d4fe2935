#include "calibration/synthetic_dataset.hpp"

#include "calibration/envelope.hpp"
#include "dem/effects.hpp"

#include <algorithm>
#include <cmath>

namespace calibration {

namespace {
// A standard normal deviate by Box-Muller from the platform-independent uniform of the effects.
double normal(dem::EffectRandom& rng) {
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

std::vector<std::pair<std::size_t, double>> digitized_rows(const std::vector<double>& strain, const std::vector<double>& stress,
                                                           int n, double strain_scale, double stress_scale) {
  std::vector<double> s(strain.size(), 0.0);
  for (std::size_t i = 1; i < strain.size(); ++i)
    s[i] = s[i - 1] + std::hypot((strain[i] - strain[i - 1]) / strain_scale, (stress[i] - stress[i - 1]) / stress_scale);
  std::vector<std::pair<std::size_t, double>> out;
  std::size_t j = 1;
  for (int k = 0; k < n; ++k) {
    const double target = s.back() * k / (n - 1);
    while (j + 1 < s.size() && s[j] < target) ++j;
    const double t = s[j] > s[j - 1] ? std::clamp((target - s[j - 1]) / (s[j] - s[j - 1]), 0.0, 1.0) : 1.0;
    out.emplace_back(j, t);
  }
  return out;
}

namespace {
// A column of the curve at a point digitized_rows gave.
double at_row(const std::vector<double>& v, std::size_t j, double w) { return (1 - w) * v[j - 1] + w * v[j]; }
}  // namespace

Dataset synthetic_dataset(const std::string& name, const dem::Parameters& p, const dem::Particles& packing,
                          const SyntheticOptions& o, int jobs) {
  const std::vector<EnvelopePoint> computed = computed_envelope(p, packing, o.pressures, jobs);
  // Full scale of the figure the curves would be drawn in: the largest strain and stress of all.
  double strain_scale = 0.0, stress_scale = 0.0, lateral_scale = 0.0;
  for (const EnvelopePoint& e : computed)
    for (std::size_t i = 0; i < e.curve.size(); ++i) {
      strain_scale = std::max(strain_scale, o.gauge ? e.gauge_axial_strain[i] : e.curve[i].first);
      stress_scale = std::max(stress_scale, e.curve[i].second);
      if (o.lateral) lateral_scale = std::max(lateral_scale, std::abs(e.lateral_strain[i]));
    }
  Dataset d;
  d.name = name;
  d.rock = "model rock";
  d.stress_measure = "sigma_1";
  d.strain_measure = o.gauge ? StrainMeasure::gauge : StrainMeasure::platen;
  // The stated uncertainty is the noise's sd (at least 0.1% of full scale: no dataset is exact).
  d.uncertainty = {std::max(o.noise_fraction, 1e-3) * stress_scale, std::max(o.noise_fraction, 1e-3) * strain_scale, NAN};
  // A lateral gauge's reading, noise of the same fraction of its own full scale.
  if (o.lateral) d.uncertainty.lateral_strain = std::max(o.noise_fraction, 1e-3) * lateral_scale;
  d.specimen_diameter = p.specimen.diameter;
  d.specimen_height = p.specimen.height;
  dem::EffectRandom rng(o.noise_seed);
  for (const EnvelopePoint& e : computed) {
    MeasuredTest t;
    t.confining_pressure = o.confining_label_factor * e.confining_pressure;
    t.type = compression_kind(e.confining_pressure);
    std::vector<double> strain, stress;
    for (std::size_t i = 0; i < e.curve.size(); ++i) {
      strain.push_back(o.gauge ? e.gauge_axial_strain[i] : e.curve[i].first);
      stress.push_back(e.curve[i].second);
    }
    const auto rows = digitized_rows(strain, stress, o.points, strain_scale, stress_scale);
    for (const auto& [j, w] : rows) {
      t.axial_strain.push_back(at_row(strain, j, w) + o.noise_fraction * strain_scale * normal(rng));
      t.sigma_1.push_back(at_row(stress, j, w) + o.noise_fraction * stress_scale * normal(rng) + o.load_cell_offset);
    }
    // Drawn after the curve's own noise, so a dataset without lateral strain is what it was.
    if (o.lateral)
      for (const auto& [j, w] : rows)
        t.lateral_strain.push_back(at_row(e.lateral_strain, j, w) + o.noise_fraction * lateral_scale * normal(rng));
    t.peak_sigma_1 = *std::max_element(t.sigma_1.begin(), t.sigma_1.end());
    if (e.confining_pressure == 0.0) {
      // A gauge nu outside (-1, 0.5) is no elastic constant (the window is already dilatant, or
      // uneven ends load the gauge's spheres unevenly): a laboratory would not report it.
      d.laboratory.E = e.E_gauge;
      if (e.nu_gauge > -1.0 && e.nu_gauge < 0.5) d.laboratory.nu = e.nu_gauge;
    }
    d.tests.push_back(std::move(t));
  }
  return d;
}

}  // namespace calibration

#include "dem/measurement.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

std::vector<std::int32_t> lateral_boundary_particles(const Particles& s, double specimen_radius) {
  double r_mean = 0.0;
  for (const double r : s.radius) r_mean += r;
  r_mean /= static_cast<double>(s.size());
  double outer = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    outer = std::max(outer, std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i]);
  outer = std::min(outer, specimen_radius);
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i] > outer - 2.0 * r_mean)
      out.push_back(static_cast<std::int32_t>(i));
  return out;
}

double lateral_strain(const Particles& s, const std::vector<std::int32_t>& boundary, double specimen_radius) {
  if (boundary.empty()) return 0.0;
  double sum = 0.0;
  for (const std::int32_t i : boundary) {
    const double rho = std::hypot(s.position[i].x(), s.position[i].y());
    const double rho0 = std::hypot(s.reference_position[i].x(), s.reference_position[i].y());
    sum += rho - rho0;
  }
  return sum / static_cast<double>(boundary.size()) / specimen_radius;
}

double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

MacroProperties macro_properties(const std::vector<StressStrainPoint>& curve) {
  MacroProperties m;
  if (curve.size() < 2) return m;
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].axial_stress > m.peak_stress) {
      m.peak_stress = curve[i].axial_stress;
      m.peak_index = i;
    }
  m.strain_at_peak = curve[m.peak_index].axial_strain;
  std::vector<double> ea, sa, el;
  // The window is the first rise through 40-60% of the peak: it ends at 60%, or at the first drop
  // of more than 2% of the peak below the running maximum (a crack burst before the peak), whose
  // reloading branch would mix post-damage points into the elastic moduli.
  double running_max = 0.0;
  for (std::size_t i = 0; i <= m.peak_index; ++i) {
    const double f = curve[i].axial_stress / m.peak_stress;
    if (f > 0.6 || curve[i].axial_stress < running_max - 0.02 * m.peak_stress) break;
    running_max = std::max(running_max, curve[i].axial_stress);
    if (f >= 0.4) {
      ea.push_back(curve[i].axial_strain);
      sa.push_back(curve[i].axial_stress);
      el.push_back(curve[i].lateral_strain);
    }
  }
  if (ea.size() < 2) {  // coarse sampling: take the two points around 50% of the peak
    ea.clear(); sa.clear(); el.clear();
    for (std::size_t i = 1; i <= m.peak_index; ++i)
      if (curve[i].axial_stress >= 0.5 * m.peak_stress) {
        for (std::size_t j : {i - 1, i}) {
          ea.push_back(curve[j].axial_strain);
          sa.push_back(curve[j].axial_stress);
          el.push_back(curve[j].lateral_strain);
        }
        break;
      }
  }
  m.E_tangent = least_squares_slope(ea, sa);
  m.nu = least_squares_slope(ea, el);  // lateral expansion positive, axial compression positive
  for (std::size_t i = 1; i <= m.peak_index; ++i)
    if (curve[i].axial_stress >= 0.5 * m.peak_stress) {
      const auto& p0 = curve[i - 1];
      const auto& p1 = curve[i];
      const double t = (0.5 * m.peak_stress - p0.axial_stress) / (p1.axial_stress - p0.axial_stress);
      const double e50 = p0.axial_strain + t * (p1.axial_strain - p0.axial_strain);
      if (e50 > 0.0) m.E_secant = 0.5 * m.peak_stress / e50;
      break;
    }
  return m;
}

}  // namespace dem

#include "calibration/model_scatter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace calibration {

SampleMoments sample_moments(const std::vector<double>& v) {
  double m = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      m += x;
      ++n;
    }
  if (n < 2) return {NAN, NAN, n};
  m /= n;
  double q = 0.0;
  for (double x : v)
    if (std::isfinite(x)) q += (x - m) * (x - m);
  return {m, q / (n - 1), n};
}

ModelScatter pooled_model_scatter(const std::vector<Curve>& measured, const std::vector<double>& pressures,
                                  const std::vector<std::vector<Curve>>& realizations, double specimens) {
  if (realizations.size() < 2) throw std::invalid_argument("pooled_model_scatter: at least two realizations");
  if (pressures.size() != measured.size()) throw std::invalid_argument("pooled_model_scatter: one pressure per test");
  for (const auto& r : realizations)
    if (r.size() != measured.size()) throw std::invalid_argument("pooled_model_scatter: a realization lacks a test");
  const std::size_t tests = measured.size();
  ModelScatter s;
  s.realizations = static_cast<int>(realizations.size());
  // Per test and point: the realizations' mean deviator and variance, and the point's segment.
  std::vector<std::vector<SampleMoments>> at(tests);
  std::vector<std::vector<int>> segment(tests);
  std::array<double, 4> var_sum{}, q2_sum{};
  std::vector<SampleMoments> peak(tests);
  std::vector<std::vector<SampleMoments>> lat(tests);
  std::array<double, 3> lat_var_sum{}, lat2_sum{};
  bool any_lateral = false;
  for (std::size_t k = 0; k < tests; ++k) {
    const Curve& m = measured[k];
    const double p = pressures[k];
    std::vector<std::vector<double>> sampled;
    std::vector<double> peaks;
    for (const auto& r : realizations) {
      sampled.push_back(sample_curve(r[k], m.strain));
      peaks.push_back(*std::max_element(r[k].sigma_1.begin(), r[k].sigma_1.end()) - p);
    }
    peak[k] = sample_moments(peaks);
    bool lateral = !m.lateral.empty();
    for (const auto& r : realizations) lateral = lateral && r[k].lateral.size() == r[k].strain.size();
    std::vector<std::vector<double>> sampled_lateral;
    if (lateral)
      for (const auto& r : realizations) sampled_lateral.push_back(sample_lateral(r[k], m.strain));
    any_lateral = any_lateral || lateral;
    const std::size_t i_peak = static_cast<std::size_t>(std::max_element(m.sigma_1.begin(), m.sigma_1.end()) - m.sigma_1.begin());
    const double q_peak = m.sigma_1[i_peak] - p;
    for (std::size_t i = 0; i < m.strain.size(); ++i) {
      std::vector<double> v;
      for (const auto& x : sampled) v.push_back(x[i] - p);
      at[k].push_back(sample_moments(v));
      const int g = i < i_peak ? static_cast<int>(segment_of(m.sigma_1[i] - p, q_peak)) : -1;  // post-peak: not pooled
      segment[k].push_back(g);
      if (g >= 0 && std::isfinite(at[k][i].variance)) {
        var_sum[static_cast<std::size_t>(g)] += at[k][i].variance;
        q2_sum[static_cast<std::size_t>(g)] += at[k][i].mean * at[k][i].mean;
      }
      if (lateral) {
        std::vector<double> l;
        for (const auto& x : sampled_lateral) l.push_back(x[i]);
        lat[k].push_back(sample_moments(l));
        if (g >= 0 && std::isfinite(lat[k][i].variance)) {
          lat_var_sum[static_cast<std::size_t>(g)] += lat[k][i].variance;
          lat2_sum[static_cast<std::size_t>(g)] += lat[k][i].mean * lat[k][i].mean;
        }
      }
    }
    constexpr auto pk = static_cast<std::size_t>(CurveSegment::peak);
    if (std::isfinite(peak[k].variance)) {
      var_sum[pk] += peak[k].variance;
      q2_sum[pk] += peak[k].mean * peak[k].mean;
    }
  }
  for (std::size_t g = 0; g < 4; ++g) s.relative_variance[g] = q2_sum[g] > 0.0 ? var_sum[g] / q2_sum[g] : 0.0;
  s.point_variance.resize(tests);
  for (std::size_t k = 0; k < tests; ++k) {
    for (std::size_t i = 0; i < at[k].size(); ++i) {
      const SampleMoments& a = at[k][i];
      // Post-peak points take the pre-peak's relative scatter (they are reported, not scored).
      const std::size_t g = segment[k][i] >= 0 ? static_cast<std::size_t>(segment[k][i]) : static_cast<std::size_t>(CurveSegment::pre_peak);
      s.point_variance[k].push_back(std::isfinite(a.mean) ? specimens * s.relative_variance[g] * a.mean * a.mean : NAN);
    }
    const double q = std::isfinite(peak[k].mean) ? peak[k].mean : 0.0;
    s.peak_variance.push_back(specimens * s.relative_variance[static_cast<std::size_t>(CurveSegment::peak)] * q * q);
  }
  if (!any_lateral) return s;
  for (std::size_t g = 0; g < 3; ++g) s.lateral_relative_variance[g] = lat2_sum[g] > 0.0 ? lat_var_sum[g] / lat2_sum[g] : 0.0;
  s.lateral_point_variance.resize(tests);
  for (std::size_t k = 0; k < tests; ++k)
    for (std::size_t i = 0; i < lat[k].size(); ++i) {
      const SampleMoments& a = lat[k][i];
      const std::size_t g = segment[k][i] >= 0 ? static_cast<std::size_t>(segment[k][i]) : static_cast<std::size_t>(CurveSegment::pre_peak);
      s.lateral_point_variance[k].push_back(std::isfinite(a.mean) ? specimens * s.lateral_relative_variance[g] * a.mean * a.mean : NAN);
    }
  return s;
}

}  // namespace calibration

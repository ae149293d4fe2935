#include "calibration/curve_residual.hpp"

#include <algorithm>
#include <stdexcept>

namespace calibration {

std::string segment_name(CurveSegment s) {
  switch (s) {
    case CurveSegment::toe: return "toe";
    case CurveSegment::linear: return "linear";
    case CurveSegment::pre_peak: return "pre_peak";
    case CurveSegment::peak: return "peak";
  }
  return "?";
}

namespace {
// sigma_1 of the computed curve at strain e (linear between its rows; NaN outside them) and the
// slope there (of the chord over a strain window of the strain uncertainty either side, at least
// the row spacing: the slope the strain's error actually sees).
// `y` is a column of c at its rows: sigma_1 or the lateral strain.
std::pair<double, double> at_strain(const Curve& c, const std::vector<double>& y, double e, double window) {
  const auto& x = c.strain;
  if (x.empty() || e < x.front() || e > x.back()) return {NAN, NAN};
  auto value = [&](double at) {
    at = std::clamp(at, x.front(), x.back());
    const std::size_t j = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), at) - x.begin());
    if (j == 0) return y[0];
    const double t = x[j] > x[j - 1] ? (at - x[j - 1]) / (x[j] - x[j - 1]) : 1.0;
    return (1.0 - t) * y[j - 1] + t * y[j];
  };
  const double lo = std::max(x.front(), e - window), hi = std::min(x.back(), e + window);
  const double slope = hi > lo ? (value(hi) - value(lo)) / (hi - lo) : 0.0;
  return {value(e), slope};
}

// A model variance at point i: 0 where none is given (an empty list or a NaN: no sample there).
double variance_at(const std::vector<double>& v, std::size_t i) { return v.empty() || !std::isfinite(v[i]) ? 0.0 : v[i]; }

// A segment's running sums over its points, and the residual they make.
struct SegmentSums {
  int points = 0;
  double sum = 0.0, sum2 = 0.0, var = 0.0, chi = 0.0;
  void add(double d, double v) {
    ++points;
    sum += d;
    sum2 += d * d;
    var += v;
    chi += d * d / v;
  }
  SegmentResidual residual() const {
    SegmentResidual r;
    r.points = points;
    if (points == 0) return r;
    r.mean = sum / points;
    r.rms = std::sqrt(sum2 / points);
    r.sd = std::sqrt(var / points);
    r.chi2 = chi / points;
    return r;
  }
};
}  // namespace

std::vector<double> sample_curve(const Curve& computed, const std::vector<double>& strains) {
  std::vector<double> v;
  for (double e : strains) v.push_back(at_strain(computed, computed.sigma_1, e, 0.0).first);
  return v;
}

std::vector<double> sample_lateral(const Curve& computed, const std::vector<double>& strains) {
  if (computed.lateral.size() != computed.strain.size()) return std::vector<double>(strains.size(), NAN);
  std::vector<double> v;
  for (double e : strains) v.push_back(at_strain(computed, computed.lateral, e, 0.0).first);
  return v;
}

CurveResidual curve_residual(const Curve& measured, const Curve& computed, double p, const PointErrors& errors) {
  const double u_stress = errors.stress, u_strain = errors.strain;
  if (!(u_stress > 0.0) || !(u_strain >= 0.0))
    throw std::invalid_argument("curve_residual: the stress uncertainty must be > 0 and the strain's >= 0");
  if (!errors.model_variance.empty() && errors.model_variance.size() != measured.strain.size())
    throw std::invalid_argument("curve_residual: the model variance needs one value per measured point");
  if (measured.strain.size() != measured.sigma_1.size() || computed.strain.size() != computed.sigma_1.size() ||
      measured.strain.empty() || computed.strain.size() < 2)
    throw std::invalid_argument("curve_residual: a curve without points or with columns of other lengths");
  for (std::size_t i = 1; i < computed.strain.size(); ++i)
    if (!(computed.strain[i] >= computed.strain[i - 1]))
      throw std::invalid_argument("curve_residual: the computed curve's strain is not monotonic");
  const bool lateral = !measured.lateral.empty() && !computed.lateral.empty();
  if ((!measured.lateral.empty() && measured.lateral.size() != measured.strain.size()) ||
      (!computed.lateral.empty() && computed.lateral.size() != computed.strain.size()))
    throw std::invalid_argument("curve_residual: a lateral strain column of another length than the axial strain");
  if (lateral && !(errors.lateral_strain > 0.0))
    throw std::invalid_argument("curve_residual: the lateral strain uncertainty must be > 0");
  if (lateral && !errors.lateral_model_variance.empty() && errors.lateral_model_variance.size() != measured.strain.size())
    throw std::invalid_argument("curve_residual: the lateral model variance needs one value per measured point");
  CurveResidual r;
  r.confining_pressure = p;
  const auto peak = std::max_element(measured.sigma_1.begin(), measured.sigma_1.end());
  const std::size_t i_peak = static_cast<std::size_t>(peak - measured.sigma_1.begin());
  r.measured_peak = *peak;
  r.computed_peak = *std::max_element(computed.sigma_1.begin(), computed.sigma_1.end());
  const double q_peak = r.measured_peak - p;
  std::array<SegmentSums, 3> stress, lateral_sums;  // toe, linear, pre_peak
  SegmentSums all, lateral_all;
  const double window = std::max(u_strain, (computed.strain.back() - computed.strain.front()) / computed.strain.size());
  for (std::size_t i = 0; i < i_peak; ++i) {
    const auto [s, slope] = at_strain(computed, computed.sigma_1, measured.strain[i], window);
    if (!std::isfinite(s)) continue;
    const auto k = static_cast<std::size_t>(segment_of(measured.sigma_1[i] - p, q_peak));
    if (lateral && std::isfinite(measured.lateral[i])) {
      const auto [l, l_slope] = at_strain(computed, computed.lateral, measured.strain[i], window);
      const double var = errors.lateral_strain * errors.lateral_strain + l_slope * l_slope * u_strain * u_strain +
                         variance_at(errors.lateral_model_variance, i);
      lateral_sums[k].add(measured.lateral[i] - l, var);
      lateral_all.add(measured.lateral[i] - l, var);
    }
    const double var = u_stress * u_stress + slope * slope * u_strain * u_strain + variance_at(errors.model_variance, i);
    stress[k].add(measured.sigma_1[i] - s, var);
    all.add(measured.sigma_1[i] - s, var);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    r.segment[k] = stress[k].residual();
    r.lateral[k] = lateral_sums[k].residual();
  }
  r.lateral_rms = lateral_all.residual().rms;
  SegmentResidual& pk = r.segment[static_cast<std::size_t>(CurveSegment::peak)];
  pk.points = 1;
  pk.mean = r.measured_peak - r.computed_peak;
  pk.rms = std::abs(pk.mean);
  pk.sd = std::sqrt(u_stress * u_stress + errors.peak_model_variance);
  pk.chi2 = (pk.mean / pk.sd) * (pk.mean / pk.sd);
  r.post_peak_points = static_cast<int>(measured.sigma_1.size() - i_peak - 1);
  r.rms = all.residual().rms;
  r.rms_relative = r.rms / r.measured_peak;
  r.noise_rms = all.residual().sd;
  r.noise_rms_relative = r.noise_rms / r.measured_peak;
  return r;
}

ChiSquare chi_square(const std::vector<CurveResidual>& r) {
  ChiSquare c;
  for (const CurveResidual& t : r) {
    for (const SegmentResidual& s : t.segment) {
      if (s.points == 0) continue;
      c.value += s.chi2;
      ++c.segments;
    }
    for (const SegmentResidual& s : t.lateral) {
      if (s.points == 0) continue;
      c.value += s.chi2;
      ++c.segments;
    }
  }
  return c;
}

double chi_square_95(int n) {
  if (n <= 0) return 0.0;
  const double a = 2.0 / (9.0 * n), z = 1.6448536269514722;
  return n * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

std::vector<double> residual_features(const std::vector<CurveResidual>& r) {
  std::vector<double> f;
  for (const CurveResidual& t : r) {
    for (const SegmentResidual& s : t.segment) f.push_back(s.points > 0 ? s.mean / s.sd : 0.0);
    for (const SegmentResidual& s : t.lateral) f.push_back(s.points > 0 ? s.mean / s.sd : 0.0);
  }
  return f;
}

Projection project(const std::vector<double>& r, const std::vector<double>& s) {
  if (r.size() != s.size()) throw std::invalid_argument("project: residual and signature differ in length");
  double rs = 0.0, rr = 0.0, ss = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    rs += r[i] * s[i];
    rr += r[i] * r[i];
    ss += s[i] * s[i];
  }
  Projection p;
  if (rr <= 0.0 || ss <= 0.0 || rs <= 0.0) return p;
  p.amplitude = rs / ss;
  p.explained = rs * rs / (rr * ss);
  return p;
}

}  // namespace calibration

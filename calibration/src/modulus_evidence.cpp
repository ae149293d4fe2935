#include "calibration/modulus_evidence.hpp"

#include "calibration/model_scatter.hpp"
#include "dem/measurement.hpp"

#include <algorithm>
#include <limits>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace calibration {

CurveModulus curve_modulus(const std::vector<double>& strain, const std::vector<double>& sigma_1, double p, double lo,
                           double hi, double q_peak) {
  CurveModulus m;
  if (sigma_1.empty()) return m;
  const std::size_t i_peak =
      static_cast<std::size_t>(std::max_element(sigma_1.begin(), sigma_1.end()) - sigma_1.begin());
  if (!std::isfinite(q_peak)) q_peak = sigma_1[i_peak] - p;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < i_peak; ++i) {
    const double q = sigma_1[i] - p;
    if (q >= lo * q_peak && q <= hi * q_peak) {
      x.push_back(strain[i]);
      y.push_back(sigma_1[i]);
    }
  }
  const dem::LeastSquaresLine line = dem::least_squares_line(x, y);
  if (!line.valid) return m;
  m.E = line.slope;
  m.relative_se = line.slope_se / std::abs(m.E);
  return m;
}

CurveModulus computed_curve_modulus(const std::vector<double>& strain, const std::vector<double>& sigma_1, double p,
                                    double lo, double hi, double measured_q_peak) {
  if (sigma_1.empty()) return {};
  const double own_q_peak = *std::max_element(sigma_1.begin(), sigma_1.end()) - p;
  return curve_modulus(strain, sigma_1, p, lo, hi, std::min(measured_q_peak, own_q_peak));
}

ModulusStep combine_modulus_readings(const std::vector<ModulusReading>& readings) {
  double w_sum = 0.0, wx_sum = 0.0;
  for (const ModulusReading& r : readings) {
    if (!std::isfinite(r.log_ratio) || !(r.variance > 0.0) || !std::isfinite(r.variance)) continue;
    w_sum += 1.0 / r.variance;
    wx_sum += r.log_ratio / r.variance;
  }
  if (!(w_sum > 0.0)) return {};
  return {wx_sum / w_sum, std::sqrt(1.0 / w_sum)};
}

SampleMoments log_moments(const std::vector<double>& v) {
  std::vector<double> l;
  for (double x : v)
    if (std::isfinite(x) && x > 0.0) l.push_back(std::log(x));
  return sample_moments(l);
}

// sample_moments already keeps only the finite readings.
SampleMoments poisson_ratio_moments(const std::vector<double>& nu) { return sample_moments(nu); }

double laboratory_poisson_z(double nu_lab, double nu, double variance, double specimens) {
  if (!(nu_lab > -1.0 && nu_lab < 0.5) || !std::isfinite(nu) || !(variance > 0.0) || !std::isfinite(variance)) return NAN;
  return (nu_lab - nu) / std::sqrt(specimens * variance);
}

double normal_score_of_t(double t, double dof) {
  if (std::isnan(t) || !(dof >= 1.0)) return NAN;
  if (std::isinf(dof) || std::isinf(t) || t == 0.0) return t;
  // The upper tail of |t|, floored where the normal quantile is still finite (|z| <= 37.5).
  const double tail = std::max(boost::math::cdf(boost::math::complement(boost::math::students_t(dof), std::abs(t))),
                               std::numeric_limits<double>::min());
  return std::copysign(boost::math::quantile(boost::math::complement(boost::math::normal(), tail)), t);
}

}  // namespace calibration

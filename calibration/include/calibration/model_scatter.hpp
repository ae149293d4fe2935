// The model's own scatter, as part of a measured point's variance (the measured-data loop, issue 13).
//
// A bonded-sphere specimen of a few hundred spheres is chaotic: a change of its parameters that no
// measurement resolves gives another realization of the same curve (a 0.6% change of the bond
// strengths moved one peak by 10%). A residual below that scatter is no evidence of anything.
//
// Estimated from a few realizations (the loop runs four), a variance per point has 3 degrees of
// freedom and its ratio d^2 / s^2 has a heavy tail (its mean is nu / (nu - 2) = 3 times that of a
// known variance): a chi2 built on it is not a chi2. So the realizations' variances are pooled, in
// relative terms, over every test and point of a segment of the curve (the scatter of a curve
// before its peak grows with its deviator, as its modulus and its damage do):
//   r_g      = sum over tests k, points i of segment g of var_ki / sum of qbar_ki^2
//   var_ki   = specimens * r_g * qbar_ki^2             (qbar: the realizations' mean deviator there)
//   r_peak   = sum over tests of var(peak_k) / sum of qbar_peak_k^2,  var_peak_k = specimens * r_peak * qbar_peak_k^2
// `specimens` = 2: the measured curve is one specimen and the computed one another realization, so
// their difference carries the scatter twice (a dataset that states its specimen-to-specimen
// scatter would replace one of the two; none of ours does).
// Segments are those of calibration/curve_residual.hpp, by the measured curve's deviator.
#pragma once

#include "calibration/curve_residual.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace calibration {

// The measured curve and the computed one are two specimens.
inline constexpr double specimens_in_residual = 2.0;

// The sample mean and variance (n - 1) of the finite values of v; NaN when fewer than two. `count`:
// how many values they were taken over (the variance's degrees of freedom are count - 1).
struct SampleMoments {
  double mean = NAN, variance = NAN;
  int count = 0;
  double dof() const { return count - 1.0; }
};
SampleMoments sample_moments(const std::vector<double>& v);

struct ModelScatter {
  std::array<double, 4> relative_variance{};      // per CurveSegment, of the deviator (peak: of the peak deviator)
  std::vector<std::vector<double>> point_variance; // Pa^2, per test, per measured point (NaN: no sample)
  std::vector<double> peak_variance;               // Pa^2, per test
  int realizations = 0;
  // The lateral strain's, pooled the same way relative to the realizations' mean lateral strain
  // (toe, linear, pre_peak); point variances per test and measured point, empty for a test
  // without a measured lateral strain (and all empty when the computed curves have none).
  std::array<double, 3> lateral_relative_variance{};
  std::vector<std::vector<double>> lateral_point_variance;
};

// `measured[k]` and `pressures[k]` per test; `realizations[r][k]` the computed curve of realization r
// for test k (strain monotonic, in the dataset's measure). At least two realizations.
ModelScatter pooled_model_scatter(const std::vector<Curve>& measured, const std::vector<double>& pressures,
                                  const std::vector<std::vector<Curve>>& realizations,
                                  double specimens = specimens_in_residual);

}  // namespace calibration

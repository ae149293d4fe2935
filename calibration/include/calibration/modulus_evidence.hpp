// What the data say about the model's E_c scale (the measured-data loop, issue 13: step 1 and every
// re-fit of the base's scales in steps 3 and 4).
//
// Two kinds of measurement read a modulus: the laboratory E (the unconfined test's gauges, the
// ISRM average over 40-60% of the peak; when the dataset gives one) and every curve's own slope in
// the dataset's strain measure. Each gives a reading of ln(measured / computed) with a variance:
// the measurement's own (a slope's standard error from its regression; a laboratory E states none,
// so 0) plus the model's scatter of that modulus between realizations, counted for both specimens
// (calibration/model_scatter.hpp). Every stiffness of the model is proportional to E_c at fixed
// K_s/K_n (Eqs. 7-8), so each reading is an estimate of ln(E_c scale); their inverse-variance mean
// is the step and its sd says whether the step is resolved.
//
// Which readings: the laboratory E whenever the dataset gives one; the curves' slopes when they are
// read by gauges on the specimen, or when there is no laboratory E. Curves read from the ram carry
// the machine and the specimen's ends as well: beside a gauge reading their slope is no evidence on
// E_c alone, and weighted in they let E_c absorb a machine compliance (named at 0.18 for a planted
// 0.5 with E_c x2, /tmp/blind/run7 case02). The price: on a specimen of a few hundred spheres the
// unconfined gauge E scatters heavily between realizations (63 to 195 GPa at one parameter set
// with 30% of the bonds open, /tmp/blind/run5 case03), and a single run's reading then resolves
// no step. The laboratory E is the only reading of the specimen's own strain where the curves are
// read from the ram (compliance is told from a soft E_c by it), so it also enters the loop's chi2
// as one more observation.
#pragma once

#include "calibration/model_scatter.hpp"

#include <cmath>
#include <vector>

namespace calibration {

// A curve's modulus: the least-squares slope of sigma_1 against strain over the points of its rise
// to the peak whose deviator q = sigma_1 - p lies in [lo, hi] of `q_peak` (NaN: the curve's own
// peak deviator; a computed curve is read over the measured one's stress range), and the slope's
// standard error relative to it (NaN with fewer than three points).
struct CurveModulus {
  double E = NAN;            // Pa
  double relative_se = NAN;  // sd(E) / E from the regression's residuals
};
CurveModulus curve_modulus(const std::vector<double>& strain, const std::vector<double>& sigma_1, double p,
                           double lo = 0.4, double hi = 0.6, double q_peak = NAN);

// A computed curve's modulus to compare with a measured one read over [lo, hi] of `measured_q_peak`:
// over [lo, hi] of the lower of that peak and its own. A model weaker than the rock fails inside the
// measured window, and its slope there reads its failure, not its stiffness (the LdB gauge reading,
// stop 32: a bond-moments probe with peaks 112-417 MPa against the measured 184-489, straight to 90%
// of its own peak, read soft there, and the step sent E_c up 1.26x on a model already 1.5x too
// stiff). Over the same fractions of its own peak it is read where it is as far from failing as the
// measured curve is over its window; a stronger model is read over the measured window as before.
CurveModulus computed_curve_modulus(const std::vector<double>& strain, const std::vector<double>& sigma_1, double p,
                                    double lo, double hi, double measured_q_peak);

// One reading of ln(E measured / E computed) and its variance (non-finite readings are skipped).
struct ModulusReading {
  double log_ratio = NAN;
  double variance = NAN;
};
// The readings' inverse-variance mean and its sd; {0, inf} when no reading is usable.
struct ModulusStep {
  double log_step = 0.0;
  double sd = INFINITY;
};
ModulusStep combine_modulus_readings(const std::vector<ModulusReading>& readings);

// The sample moments of ln v over the finite positive values (variance NaN with fewer than two): the
// relative scatter of a modulus between realizations, symmetric for a quantity that is positive and
// heavy-tailed; `count` is how many readings it rests on.
SampleMoments log_moments(const std::vector<double>& v);

// The laboratory Poisson's ratio against the model's: nu is independent of E_c and of the bond
// strengths (Eqs. 7-8: it depends on K_s/K_n and the packing's structure alone), so no rescale of
// the base moves it, and it enters the loop's chi2 as an observation the base must meet as it is.
// Its scatter is the model's between realizations, of nu itself: the sample variance over the
// finite readings (variance NaN with fewer than two; `count` of them). A reading is d(lateral) / d(axial strain) over the
// window, as a laboratory reads it, and counts outside (-1, 0.5): a small specimen that cracks
// before 40% of its peak dilates (0.56-0.99 on 300 spheres at the strengths of blind case03), a
// difference from an elastic rock the residual must see, not drop.
SampleMoments poisson_ratio_moments(const std::vector<double>& nu);
// (nu_lab - nu) over the sd of that difference: the variance counted for both specimens, the
// measured one and the computed one. NaN when the laboratory nu is outside (-1, 0.5), the reading
// is not finite (NaN: the gauge read no modulus), or the variance is unusable.
double laboratory_poisson_z(double nu_lab, double nu, double variance, double specimens);

// The normal score of a reading t over an sd that was estimated with `dof` degrees of freedom: the
// standard normal deviate with t's tail probability under Student's t (the same sign). A laboratory
// reading against the model's, over the sd its realizations gave, is t-distributed, not normal:
// four realizations (3 degrees of freedom) put the sd below a third of the true one in one case of
// ten (chi-square, 3 dof: P(s^2 < sigma^2 / 9) = 0.09), and then a reading an ordinary realization
// gives weighs like a 10-sd miss. Its square is a chi-square variate of one degree of freedom, as
// every other term of the loop's chi2 is, so chi2 keeps its 95% point. t itself for dof infinite;
// NaN for t NaN or dof < 1.
double normal_score_of_t(double t, double dof);

}  // namespace calibration

// The residual of a computed stress-strain curve against a measured one, with its structure: where
// along the curve it lies, its sign and its size against the dataset's stated uncertainty (the
// measured-data loop, issue 13, step 2).
//
// Where along the curve: the measured curve's rise to its peak is cut by the deviator q = sigma_1 - p
// as a fraction of the measured peak deviator q_peak:
//   toe       q < 0.3 q_peak   (crack closure, seating, end effects)
//   linear    0.3 - 0.7 q_peak (the straight part a modulus is read from, ISRM 40-60% inside it)
//   pre_peak  0.7 q_peak to the peak (dilatant softening)
//   peak      the peak sigma_1 itself, one value per test
// At each measured point of a segment the residual is the measured sigma_1 minus the computed
// sigma_1 at the same axial strain (the computed curve is strain-controlled, so its strain is
// monotonic and it is interpolated linearly; points beyond its last strain are not compared).
// The post-peak branch is reported (its points beyond the peak are counted) but not scored: the
// laboratory's post-peak depends on the machine's control (class II curves turn back in strain) and
// the DEM's on its loading rate.
//
// A point's error: the stated stress uncertainty u_s and the strain uncertainty u_e moved onto the
// stress axis by the computed curve's local slope, var = u_s^2 + (d sigma / d e)^2 u_e^2 (errors in
// both coordinates; on the linear part the strain's error dominates).
// Lateral strain, where the measured curve has it (expansion positive): measured minus computed
// lateral strain at the same axial strain, in the segments toe, linear and pre_peak of the same
// points (by the measured deviator), each one more observation. A point's variance: the stated
// lateral-strain uncertainty, the axial strain's moved by the computed lateral curve's slope, and
// the model's scatter of the lateral strain. Where Poisson's ratio and the dilatancy before the
// peak are read (nu is out of reach for the base model, README "Calibration").
// Correlated residuals: neighbouring points of a digitized curve are not independent observations
// (a smooth curve's residual is smooth), so a segment counts as one observation: the mean over its
// points of residual^2 / var is its chi-square term (about one per segment when the residual is the
// stated noise alone).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace calibration {

enum class CurveSegment { toe, linear, pre_peak, peak };
inline constexpr std::array<CurveSegment, 4> scored_segments = {CurveSegment::toe, CurveSegment::linear,
                                                                 CurveSegment::pre_peak, CurveSegment::peak};
std::string segment_name(CurveSegment s);

// The upper ends of toe and linear as fractions of the measured peak deviator.
inline constexpr double toe_end_fraction = 0.3, linear_end_fraction = 0.7;
// The segment of a point before the peak with deviator q on a curve whose peak deviator is q_peak.
inline CurveSegment segment_of(double q, double q_peak) {
  return q < toe_end_fraction * q_peak ? CurveSegment::toe : q < linear_end_fraction * q_peak ? CurveSegment::linear : CurveSegment::pre_peak;
}

struct SegmentResidual {
  int points = 0;            // measured points compared (1 for peak; 0: none, not scored)
  double mean = 0.0;         // Pa, signed mean of measured - computed
  double rms = 0.0;          // Pa
  double sd = 0.0;           // Pa, the points' error, sqrt(mean var)
  double chi2 = 0.0;         // mean of residual^2 / var
};

struct CurveResidual {
  double confining_pressure = 0.0;         // Pa
  std::array<SegmentResidual, 4> segment;  // by CurveSegment
  int post_peak_points = 0;                // measured points after the peak (not scored)
  double measured_peak = 0.0, computed_peak = 0.0;  // Pa, sigma_1
  // Root-mean-square over every compared pre-peak point (Pa), and relative to the measured peak.
  double rms = 0.0, rms_relative = 0.0;
  // The rms a right model is expected to leave over the same points: the square root of their mean
  // variance (the stated errors and the model's scatter, as chi2 weighs them; Pa, and relative to
  // the measured peak). An rms at this floor is a chi2 of one per point: below it nothing is resolved.
  double noise_rms = 0.0, noise_rms_relative = 0.0;
  // Lateral strain (toe, linear, pre_peak by CurveSegment; points 0 where the dataset has none):
  // mean, rms and sd in strain, and the rms over every compared pre-peak point.
  std::array<SegmentResidual, 3> lateral;
  double lateral_rms = 0.0;
  bool has_lateral() const { return lateral[0].points + lateral[1].points + lateral[2].points > 0; }
};

// A curve as the loop compares it: axial strain (the dataset's measure) and sigma_1 (Pa), and the
// lateral strain at the same rows (expansion positive; empty: not measured or not computed).
struct Curve {
  std::vector<double> strain, sigma_1, lateral;
};

// What a point's variance is made of: the stated uncertainties and, optionally, the model's own
// scatter at each measured point (Pa^2; empty: none) and at the peak: a bonded-sphere specimen of a
// few hundred spheres is chaotic, so an unresolvable change of its parameters gives another
// realization of the same curve, and a residual below that scatter is no evidence of anything.
struct PointErrors {
  double stress = 0.0;                  // Pa, one sd
  double strain = 0.0;                  // one sd
  std::vector<double> model_variance;   // Pa^2, per measured point
  double peak_model_variance = 0.0;     // Pa^2
  double lateral_strain = 0.0;          // one sd of a lateral reading (> 0 when a curve has one)
  std::vector<double> lateral_model_variance;  // per measured point (empty: none)
};

// `computed` must have a monotonic strain (the loop drops a curve's rows where it turns back).
CurveResidual curve_residual(const Curve& measured, const Curve& computed, double confining_pressure,
                             const PointErrors& errors);

// The computed curve's sigma_1 at each of `strains` (linear between rows; NaN outside them).
std::vector<double> sample_curve(const Curve& computed, const std::vector<double>& strains);
// The same for its lateral strain (all NaN when it has none).
std::vector<double> sample_lateral(const Curve& computed, const std::vector<double>& strains);

// chi2 of a set of residuals (the sum of the scored segments' terms) and how many entered it.
struct ChiSquare {
  double value = 0.0;
  int segments = 0;
};
ChiSquare chi_square(const std::vector<CurveResidual>& r);

// The one-sided 95% point of a chi-square with n degrees of freedom (Wilson-Hilferty): a residual
// whose chi2 lies above it is larger than the stated noise explains.
double chi_square_95(int n);

// The residual's signed structure as a vector: per test, each scored segment's mean over its sd,
// then each lateral segment's (0 where a segment has no points). What a candidate effect's
// signature is compared with.
std::vector<double> residual_features(const std::vector<CurveResidual>& r);

// How much of the residual's structure a signature explains: the least-squares amplitude a of
// r ~ a s and the fraction of |r|^2 it removes, (r.s)^2 / (|r|^2 |s|^2); 0 when a < 0 (the effect
// pushes the wrong way) or either vector vanishes.
struct Projection {
  double amplitude = 0.0, explained = 0.0;
};
Projection project(const std::vector<double>& residual, const std::vector<double>& signature);

}  // namespace calibration
